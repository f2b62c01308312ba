#include "wavanim/bake/codec/reference_decoder.h"

#include <algorithm>

#include "wavanim/base/error.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {

std::vector<double> DequantisedCoefficients(const WaveletClip& clip, int a, int level_of_detail) {
  const int n = clip.frame_count();
  std::vector<std::int32_t> q(n);
  clip.ReadQuantised(a, q.data());
  const int dropped = std::clamp(level_of_detail, 0, clip.detail_levels());
  if (dropped > 0 && clip.resident()) {  // the keys, and the linear prediction between them
    const int K = static_cast<int>(clip.resident_layout().block_frames);
    for (int first = 0; first + 1 < n; first += K) {
      const int len = std::min(K, n - 1 - first);
      for (int j = 1; j < len; ++j) q[first + j] = static_cast<std::int32_t>(q[first] + wclip::ResidentPrediction(std::int64_t{q[first + len]} - q[first], j, len));
    }
  } else if (dropped > 0) {
    for (int i = clip.SegmentBegin(clip.levels() + 1 - dropped); i < n; ++i) q[i] = 0;
  }
  std::vector<double> c(clip.frame_count());
  for (int s = 0; s <= clip.levels(); ++s) {
    const double step = clip.CoefficientStep(a, s);
    for (int i = clip.SegmentBegin(s); i < clip.SegmentBegin(s + 1); ++i) c[i] = step * q[i];
  }
  return c;
}

std::size_t LevelOfDetailBytes(const WaveletClip& clip, int level_of_detail) {
  const int dropped = std::clamp(level_of_detail, 0, clip.detail_levels());
  if (dropped == 0) return clip.size_bytes();
  if (clip.resident()) {
    const auto* table = reinterpret_cast<const std::uint32_t*>(clip.payload() + clip.resident_layout().block_table_offset);
    return clip.size_bytes() - (table[clip.resident_layout().block_count] - table[0]);
  }
  std::size_t planes = 0;
  for (int s = clip.levels() + 1 - dropped; s <= clip.levels(); ++s)
    for (int c = 0; c < wclip::kLaneSizeCount; ++c) planes += std::size_t{clip.plane(s, c).lanes} * clip.plane(s, c).lane_bytes * clip.SegmentLength(s);
  return clip.size_bytes() - planes;
}

ClipSignals DecodeSignals(const WaveletClip& clip, const Skeleton& skeleton, int level_of_detail) {
  if (std::string why = clip.CheckSkeleton(skeleton); !why.empty()) throw Error("cannot decode the clip: " + why);
  const int n = clip.frame_count();
  // An Euler joint the clip stores as a rotation vector (or, all three
  // collapsed, as its rest rotation — what the runtime then plays) decodes
  // through the rotation-vector layout.
  std::vector<std::uint8_t> as_rotation_vector(clip.joint_count(), 0);
  for (int j = 0; j < clip.joint_count(); ++j)
    as_rotation_vector[j] = HasFullEulerRotation(skeleton, j) && clip.joints()[j].rotation_source != static_cast<std::uint8_t>(wclip::RotationSource::kEuler);
  ClipSignals out = SignalLayout(skeleton, as_rotation_vector);
  out.frame_count = n;
  std::vector<double> scratch(n);
  for (ClipSignal& s : out.signals) s.values.assign(n, DefaultSignalValue(skeleton, s.joint, s.kind));
  // Each stored signal replaces the layout signal of the same joint and kind.
  for (int j = 0; j < clip.joint_count(); ++j) {
    const wclip::JointEntry& je = clip.joints()[j];
    for (int i = je.first_signal; i < je.first_signal + je.signal_count; ++i) {
      const wclip::SignalEntry& e = clip.signals()[i];
      ClipSignal* target = nullptr;
      for (ClipSignal& s : out.signals)
        if (s.joint == j && static_cast<int>(s.kind) == e.kind) target = &s;
      if (target == nullptr) throw Error("cannot decode the clip: it stores a signal joint " + skeleton.joints[j].name + " has no channel for");
      if (e.flags & wclip::kAnimated) {
        target->values = DequantisedCoefficients(clip, e.index, level_of_detail);
        wavelet::Inverse<double>(target->values, scratch, clip.levels());
      } else {
        target->values.assign(n, clip.ConstantValue(e));
      }
    }
  }
  return out;
}

Clip DecodeWaveletClip(const WaveletClip& clip, std::shared_ptr<const Skeleton> skeleton, DecodeCache* cache, int level_of_detail) {
  ClipSignals signals = DecodeSignals(clip, *skeleton, level_of_detail);
  Clip out;
  out.skeleton = std::move(skeleton);
  out.sample_rate = clip.sample_rate();
  out.Allocate(clip.frame_count());
  const bool reuse = cache && cache->clip.skeleton == out.skeleton && cache->clip.frame_count == out.frame_count;
  SignalsToClip(signals, &out, reuse ? &cache->signals : nullptr, reuse ? &cache->clip : nullptr);
  if (cache) cache->signals = std::move(signals), cache->clip = out;
  return out;
}

}  // namespace wavanim

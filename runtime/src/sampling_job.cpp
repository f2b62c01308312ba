#include "wavanim/runtime/sampling_job.h"

#include <algorithm>
#include <cmath>

#include "wavanim/runtime/signal_pose.h"
#include "wavanim/runtime/two_bone_ik.h"
#include "wavanim/runtime/wavelet_synthesis.h"

namespace wavanim {

void SamplingContext::Resize(int max_signals) {
  const std::size_t n = static_cast<std::size_t>(std::max(max_signals, 0));
  for (int i = 0; i < 2; ++i) {
    values_[i].assign(n, 0.0f);
    decoded_[i].assign((n + 63) / 64, 0);
  }
  Invalidate();
}

void SamplingContext::Invalidate() {
  clip_id_ = 0;
  frame_ = -1;
  for (auto& bits : decoded_) std::fill(bits.begin(), bits.end(), 0);
}

std::size_t SamplingContext::size_bytes() const {
  return sizeof(*this) + 2 * (values_[0].capacity() * sizeof(float) + decoded_[0].capacity() * sizeof(std::uint64_t));
}

void ClipFrameAt(const WaveletClip& clip, float time, bool loop, int* frame, float* alpha) {
  const int n = clip.frame_count();
  if (n <= 1 || !std::isfinite(time)) {
    *frame = 0;
    *alpha = 0.0f;
    return;
  }
  const double rate = clip.sample_rate(), period = (n - 1) / rate;
  double t = time;
  if (loop) {
    t = std::fmod(t, period);
    if (t < 0) t += period;
  }
  const double u = std::clamp(t * rate, 0.0, static_cast<double>(n - 1));
  const int f = std::min(static_cast<int>(u), n - 1);
  *frame = f;
  *alpha = f >= n - 1 ? 0.0f : static_cast<float>(u - f);
}

namespace {

// Decodes animated signal `a` at the stored frame whose synthesis row is `row`.
float DecodeSignal(const WaveletClip& clip, const wclip::AnimatedEntry& a, const wavelet::SynthesisRow& row) {
  const int segments = clip.levels() + 1;
  std::uint64_t bit = a.bit_offset;
  float value = 0.0f;
  int k = 0;
  for (int s = 0; s < segments; ++s) {
    const int end = row.segment_end[s];
    const int width = a.width[s];
    const float step = clip.SegmentStep(a, s);
    if (width == 0) {
      if (s == 0) {  // every approximation coefficient equals the bias
        float sum = 0.0f;
        for (; k < end; ++k) sum += row.weight[k];
        value += sum * static_cast<float>(a.approximation_bias) * step;
      }
      k = end;
      continue;
    }
    const std::int32_t bias = s == 0 ? a.approximation_bias : -(1 << (width - 1));
    const std::uint32_t begin = static_cast<std::uint32_t>(clip.SegmentBegin(s));
    float acc = 0.0f;
    for (; k < end; ++k) {
      const std::uint64_t at = bit + static_cast<std::uint64_t>(row.index[k] - begin) * width;
      acc += row.weight[k] * static_cast<float>(static_cast<std::int32_t>(clip.ReadBits(at, width)) + bias);
    }
    value += acc * step;
    bit += static_cast<std::uint64_t>(width) * clip.SegmentLength(s);
  }
  return value;
}

bool Masked(std::span<const std::uint8_t> mask, int joint) { return !mask.empty() && mask[joint] == 0; }

// A foot is corrected only when it, its knee, its hip and every joint above are sampled.
bool FootChainSampled(const Skeleton& skeleton, std::span<const std::uint8_t> mask, int foot) {
  if (mask.empty()) return true;
  for (int j = foot; j >= 0; j = skeleton.joints[j].parent)
    if (mask[j] == 0) return false;
  return true;
}

// Decodes one value slot if not yet decoded.
template <typename Decode>
void DecodeSlot(int slot, float* values, std::uint64_t* decoded, Decode decode) {
  std::uint64_t& word = decoded[slot >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (slot & 63);
  if (word & bit) return;
  word |= bit;
  values[slot] = decode();
}

// Decodes into values[] every signal of the sampled joints not yet decoded,
// then the foot-correction signals of the sampled feet (slots after the
// signal table's, three per foot).
void DecodeFrame(const WaveletClip& clip, const Skeleton& skeleton, int frame, std::span<const std::uint8_t> mask, float* values,
                 std::uint64_t* decoded) {
  wavelet::SynthesisRow row;
  bool have_row = false;
  auto decode_animated = [&](int a) {
    if (!have_row) {
      wavelet::SynthesisWeightsFast(clip.frame_count(), clip.levels(), frame, &row);
      have_row = true;
    }
    return DecodeSignal(clip, clip.animated()[a], row);
  };
  const auto joints = clip.joints();
  const auto signals = clip.signals();
  for (int j = 0; j < clip.joint_count(); ++j) {
    if (Masked(mask, j)) continue;
    const wclip::JointEntry& je = joints[j];
    for (int i = je.first_signal; i < je.first_signal + je.signal_count; ++i) {
      const wclip::SignalEntry& s = signals[i];
      if (s.flags & wclip::kAnimated) DecodeSlot(i, values, decoded, [&] { return decode_animated(s.index); });
      else DecodeSlot(i, values, decoded, [&] { return clip.ConstantValue(s); });
    }
  }
  const int first_foot_slot = static_cast<int>(signals.size());
  for (std::size_t f = 0; f < clip.feet().size(); ++f) {
    const wclip::FootEntry& foot = clip.feet()[f];
    if (!FootChainSampled(skeleton, mask, foot.joint)) continue;
    for (int a = 0; a < 3; ++a)
      DecodeSlot(first_foot_slot + 3 * static_cast<int>(f) + a, values, decoded, [&] { return decode_animated(static_cast<int>(foot.first_animated) + a); });
  }
}

// Moves each sampled, corrected foot onto (decoded foot position + correction).
void ApplyFootCorrections(const WaveletClip& clip, const Skeleton& skeleton, std::span<const std::uint8_t> mask, const float* v0,
                          const float* v1, float alpha, std::span<Transform> pose) {
  const int first_foot_slot = static_cast<int>(clip.signals().size());
  for (std::size_t f = 0; f < clip.feet().size(); ++f) {
    const int foot = clip.feet()[f].joint;
    if (!FootChainSampled(skeleton, mask, foot)) continue;
    const int knee = skeleton.joints[foot].parent, hip = skeleton.joints[knee].parent;
    const int up = skeleton.joints[hip].parent;
    Transform parent;  // model-space transform of the hip's parent: compose upwards
    for (int j = up; j >= 0; j = skeleton.joints[j].parent) parent = Compose(pose[j], parent);
    const Transform foot_model = Compose(Compose(Compose(parent, pose[hip]), pose[knee]), pose[foot]);
    glm::vec3 correction;
    for (int a = 0; a < 3; ++a) {
      const int slot = first_foot_slot + 3 * static_cast<int>(f) + a;
      correction[a] = v1 ? v0[slot] + alpha * (v1[slot] - v0[slot]) : v0[slot];
    }
    TwoBoneIk<float>(parent, &pose[hip], &pose[knee], pose[foot], foot_model.translation + correction);
  }
}

}  // namespace

bool SamplingJob::Validate() const {
  if (clip == nullptr || clip->empty() || clip->entropy_coded() || skeleton == nullptr || context == nullptr) return false;
  if (skeleton->joint_count() != clip->joint_count()) return false;
  if (output.size() < static_cast<std::size_t>(clip->joint_count())) return false;
  if (!joint_mask.empty() && joint_mask.size() < static_cast<std::size_t>(clip->joint_count())) return false;
  return static_cast<std::size_t>(context->max_signals()) >= clip->signals().size() + 3 * clip->feet().size();
}

bool SamplingJob::Run() const {
  if (!Validate()) return false;
  SamplingContext& ctx = *context;
  int frame;
  float alpha;
  ClipFrameAt(*clip, time, loop, &frame, &alpha);
  const int next = std::min(frame + 1, clip->frame_count() - 1);
  const std::size_t words = (clip->signals().size() + 3 * clip->feet().size() + 63) / 64;
  if (ctx.clip_id_ != clip->content_id()) {
    ctx.Invalidate();
    ctx.clip_id_ = clip->content_id();
  }
  if (frame != ctx.frame_) {
    if (frame == ctx.frame_ + 1) {  // forward by one stored frame: the old "next" is the new "current"
      std::swap(ctx.values_[0], ctx.values_[1]);
      std::swap(ctx.decoded_[0], ctx.decoded_[1]);
      std::fill(ctx.decoded_[1].begin(), ctx.decoded_[1].begin() + words, 0);
    } else {
      for (auto& bits : ctx.decoded_) std::fill(bits.begin(), bits.begin() + words, 0);
    }
    ctx.frame_ = frame;
  }
  DecodeFrame(*clip, *skeleton, frame, joint_mask, ctx.values_[0].data(), ctx.decoded_[0].data());
  if (alpha > 0.0f) DecodeFrame(*clip, *skeleton, next, joint_mask, ctx.values_[1].data(), ctx.decoded_[1].data());
  const float* v1 = alpha > 0.0f ? ctx.values_[1].data() : nullptr;
  SignalsToLocalPose(*clip, *skeleton, ctx.values_[0].data(), v1, alpha, joint_mask, output);
  if (!clip->feet().empty()) ApplyFootCorrections(*clip, *skeleton, joint_mask, ctx.values_[0].data(), v1, alpha, output);
  return true;
}

}  // namespace wavanim

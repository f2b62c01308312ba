#include "wavanim/bake/codec/wavelet_clip_writer.h"

#include "wavanim/runtime/resident_clip_builder.h"

#include <algorithm>
#include <cstring>

#include "wavanim/base/binary_io.h"
#include "wavanim/bake/codec/range_encoder.h"
#include "wavanim/runtime/compact_clip.h"
#include "wavanim/runtime/packed_clip_builder.h"
#include "wavanim/base/error.h"
#include "wavanim/runtime/crc32.h"

namespace wavanim {

namespace {

void F32(ByteWriter& w, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  w.U32(bits);
}
void U16(ByteWriter& w, std::uint16_t v) {
  w.U8(static_cast<std::uint8_t>(v & 0xFF));
  w.U8(static_cast<std::uint8_t>(v >> 8));
}

}  // namespace

std::string WriteSkeletonSection(const Skeleton& skeleton, double source_unit_in_metres) {
  ByteWriter w;
  w.U32(static_cast<std::uint32_t>(skeleton.joints.size()));
  w.U32(static_cast<std::uint32_t>(skeleton.end_sites.size()));
  w.U32(static_cast<std::uint32_t>(skeleton.channels.size()));
  w.U32(0);
  w.F64(source_unit_in_metres);
  for (const Joint& j : skeleton.joints) {
    if (j.name.size() > 0xFFFF) throw Error("joint name longer than 65535 bytes");
    U16(w, static_cast<std::uint16_t>(j.name.size()));
    for (const char c : j.name) w.U8(static_cast<std::uint8_t>(c));
    w.U32(static_cast<std::uint32_t>(j.parent));
    for (int a = 0; a < 3; ++a) F32(w, j.rest.translation[a]);
    F32(w, j.rest.rotation.x), F32(w, j.rest.rotation.y), F32(w, j.rest.rotation.z), F32(w, j.rest.rotation.w);
    for (int a = 0; a < 3; ++a) F32(w, j.rest.scale[a]);
    w.U8(static_cast<std::uint8_t>(j.rotation_order));
    const glm::quat identity(1, 0, 0, 0);
    const bool frames = j.pre_rotation != identity || j.post_rotation != identity;
    w.U8(frames ? 1 : 0);
    if (frames) {
      for (const glm::quat& q : {j.pre_rotation, j.post_rotation}) F32(w, q.x), F32(w, q.y), F32(w, q.z), F32(w, q.w);
    }
  }
  for (const EndSite& e : skeleton.end_sites) {
    w.U32(static_cast<std::uint32_t>(e.parent));
    for (int a = 0; a < 3; ++a) F32(w, e.offset[a]);
  }
  for (const Channel& c : skeleton.channels) {
    w.U32(static_cast<std::uint32_t>(c.joint));
    w.U8(static_cast<std::uint8_t>(c.type));
    w.U8(c.has_limits ? 1 : 0);
    F32(w, c.lower);
    F32(w, c.upper);
  }
  return std::move(w.bytes());
}

namespace {

// The packed tables of the contents (everything but the coefficients).
wclip::PackedClipTables PackedTables(const WaveletClipContents& c, const std::string& skeleton_section) {
  using namespace wclip;
  const Skeleton& skeleton = *c.skeleton;
  PackedClipTables t;
  t.skeleton_hash = skeleton.LayoutHash();
  t.frame_count = static_cast<std::uint32_t>(c.frame_count);
  t.sample_rate = c.sample_rate;
  t.levels = c.levels;
  for (int s = 0; s < kMaxSegments; ++s) t.segment_gain[s] = c.segment_gain[s];
  std::size_t signal = 0;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    JointEntry e{};
    e.first_signal = static_cast<std::uint16_t>(signal);
    while (signal < c.signals.size() && c.signals[signal].joint == j) ++signal;
    if (signal - e.first_signal > 0xFF) throw Error("wavelet clip writer: a joint has more than 255 signals");
    e.signal_count = static_cast<std::uint8_t>(signal - e.first_signal);
    e.rotation_source = static_cast<std::uint8_t>(c.rotation_source[j]);
    t.joints.push_back(e);
  }
  if (signal != c.signals.size()) throw Error("wavelet clip writer: signals are not sorted by joint");
  for (const WaveletClipContents::Signal& sig : c.signals) {
    SignalEntry e{};
    e.kind = static_cast<std::uint8_t>(sig.kind);
    e.flags = sig.animated ? kAnimated : 0;
    e.index = static_cast<std::uint16_t>(sig.animated ? sig.animated_index : t.constants.size());
    if (!sig.animated) t.constants.push_back(sig.constant);
    t.signals.push_back(e);
  }
  for (const QuantisedSignal& q : c.animated) {
    AnimatedEntry e{};
    for (int s = 0; s <= c.levels; ++s)
      if (q.width[s] > kMaxWidth) throw Error("coefficient width " + std::to_string(q.width[s]) + " exceeds the format's " + std::to_string(kMaxWidth));
    e.step = q.step;
    e.approximation_bias = q.approximation_bias;
    std::memcpy(e.width, q.width, kMaxSegments);
    t.animated.push_back(e);
  }
  for (const WaveletClipContents::Foot& f : c.feet) {
    FootEntry e{};
    e.joint = static_cast<std::uint16_t>(f.joint);
    e.first_animated = static_cast<std::uint32_t>(f.first_animated);
    t.feet.push_back(e);
  }
  t.skeleton_section = {reinterpret_cast<const std::byte*>(skeleton_section.data()), skeleton_section.size()};
  t.annotation_section = {reinterpret_cast<const std::byte*>(c.annotation_section.data()), c.annotation_section.size()};
  return t;
}

std::string WritePackedClip(const WaveletClipContents& c, const wclip::PackedClipTables& tables) {
  wclip::PackedClipLayout layout;
  if (std::string e = wclip::LayOutPackedClip(tables, &layout); !e.empty()) throw Error("wavelet clip writer: " + e);
  std::string out(layout.header.total_size, '\0');
  auto* file = reinterpret_cast<std::uint8_t*>(out.data());
  wclip::WritePackedClipTables(tables, layout, file);
  for (std::size_t a = 0; a < c.animated.size(); ++a)
    if (!wclip::WriteSignalLanes(layout.planes, tables.animated, static_cast<int>(a), layout.segment_begin, c.animated[a].q.data(), layout.payload(file)))
      throw Error("wavelet clip writer: a coefficient of animated signal " + std::to_string(a) + " does not fit its width");
  wclip::SealPackedClip(file);
  return out;
}

// -0 and +0 are the same value everywhere in a clip; the compact form codes +0.
float Canonical(float v) { return v == 0.0f ? 0.0f : v; }

std::string WriteCompactClip(const WaveletClipContents& c, const wclip::PackedClipTables& packed, CompactWriterCache* cache) {
  using namespace wclip;
  const int joints = static_cast<int>(packed.joints.size());
  // The compact form derives the signal order (joint, then kind), the
  // animated and constant indices and the foot signals' places from the
  // tables: the contents must already be in that order.
  CompactTables t;
  std::memcpy(t.segment_gain, c.segment_gain, sizeof t.segment_gain);
  t.rotation_source.resize(joints), t.kinds.resize(joints), t.animated_kinds.resize(joints);
  int animated = 0;
  for (int j = 0; j < joints; ++j) {
    const JointEntry& e = packed.joints[j];
    t.rotation_source[j] = e.rotation_source;
    int previous_kind = -1;
    for (int i = e.first_signal; i < e.first_signal + e.signal_count; ++i) {
      const SignalEntry& s = packed.signals[i];
      if (s.kind <= previous_kind) throw Error("wavelet clip writer: a joint's signals are not in kind order");
      previous_kind = s.kind;
      t.kinds[j] |= static_cast<std::uint16_t>(1 << s.kind);
      if (s.flags & kAnimated) {
        if (s.index != animated++) throw Error("wavelet clip writer: animated signals are not numbered in signal order");
        t.animated_kinds[j] |= static_cast<std::uint16_t>(1 << s.kind);
      } else {
        t.constants.push_back(Canonical(packed.constants[s.index]));
      }
    }
  }
  // The signals are in the same order (joint, then kind), so the constants' grids follow them.
  for (const WaveletClipContents::Signal& s : c.signals)
    if (!s.animated) t.constant_grid.push_back(s.constant_grid);
  for (std::size_t f = 0; f < packed.feet.size(); ++f) {
    if (packed.feet[f].first_animated != animated + 3 * f) throw Error("wavelet clip writer: foot corrections do not follow the signals");
    t.foot_joints.push_back(packed.feet[f].joint);
  }
  if (packed.animated.size() != animated + 3 * packed.feet.size()) throw Error("wavelet clip writer: animated entries without a signal or foot");
  for (const AnimatedEntry& e : packed.animated) t.steps.push_back(e.step);

  int begin[kMaxSegments + 1];
  SegmentBegins(c.frame_count, c.levels, begin);
  std::string blocks;
  std::vector<const std::int32_t*> signals;
  for (const auto& e : c.animated) signals.push_back(e.q.data());
  CompactWriterCache local;
  CompactWriterCache& kept = cache ? *cache : local;
  PredictionChooser& predictions = kept.predictions;
  predictions.Update(signals, c.frame_count, begin, c.levels + 1);
  const std::size_t block_count = (c.animated.size() + kBlockSignals - 1) / kBlockSignals;
  kept.blocks.resize(block_count);
  for (std::size_t first = 0; first < c.animated.size(); first += kBlockSignals) {
    const std::size_t end = std::min(c.animated.size(), first + kBlockSignals);
    // A block's stream follows from its signals alone (predictions reference
    // only signals of the block): unchanged signals, the same stream.
    CompactWriterCache::Block& block = kept.blocks[first / kBlockSignals];
    std::vector<std::uint64_t> versions;
    for (std::size_t a = first; a < end; ++a) versions.push_back(predictions.version(static_cast<int>(a)));
    if (versions == block.versions) {
      t.block_sizes.push_back(static_cast<std::uint32_t>(block.stream.size()));
      blocks += block.stream;
      continue;
    }
    // The signals before the first changed one coded as before: resume there.
    std::size_t same = 0;
    if (block.versions.size() == versions.size())
      while (same < versions.size() && versions[same] == block.versions[same]) ++same;
    rc::RangeEncoder encoder;
    CoefficientModels models;
    if (same > 0) {
      encoder.Restore(block.state_before[same], block.stream);
      models = block.models_before[same];
    }
    block.state_before.resize(versions.size());
    block.models_before.resize(versions.size());
    for (std::size_t a = first + same; a < end; ++a) {
      block.state_before[a - first] = encoder.Save();
      block.models_before[a - first] = models;
      SegmentPrediction prediction[kMaxSegments];
      predictions.Choose(static_cast<int>(a), static_cast<int>(first), prediction);  // references stay in the block
      std::vector<std::int32_t> q = c.animated[a].q;
      if (!CodeCoefficients(encoder, models, q.data(), begin, c.levels + 1, prediction, static_cast<int>(a - first),
                            [&](int d) { return signals[a - static_cast<std::size_t>(d)]; }))
        throw Error("wavelet clip writer: animated signal " + std::to_string(a) + " has a coefficient beyond the coder's 2^30");
    }
    block.stream = encoder.Finish();
    block.versions = std::move(versions);
    t.block_sizes.push_back(static_cast<std::uint32_t>(block.stream.size()));
    blocks += block.stream;
  }
  rc::RangeEncoder table_encoder;
  CompactTables coded = t;
  CodeCompactTables(table_encoder, coded, joints, c.levels, !packed.feet.empty());
  const std::string table = table_encoder.Finish();

  CompactHeader h{};
  std::memcpy(h.magic, kCompactMagic, 4);
  h.version = kCompactVersion;
  h.byte_order = kByteOrderMark;
  h.skeleton_hash = packed.skeleton_hash;
  h.frame_count = packed.frame_count;
  h.sample_rate = packed.sample_rate;
  h.joint_count = static_cast<std::uint16_t>(joints);
  h.levels = static_cast<std::uint8_t>(c.levels);
  h.flags = static_cast<std::uint8_t>((packed.skeleton_section.empty() ? 0 : kHasSkeleton) | (packed.feet.empty() ? 0 : kHasFootCorrection) |
                                      (packed.annotation_section.empty() ? 0 : kHasAnnotations));
  h.table_size = static_cast<std::uint32_t>(table.size());
  h.skeleton_size = static_cast<std::uint32_t>(packed.skeleton_section.size());
  h.annotation_size = static_cast<std::uint32_t>(packed.annotation_section.size());
  const std::uint64_t total = sizeof h + table.size() + blocks.size() + packed.annotation_section.size() + packed.skeleton_section.size();
  if (total > 0xFFFFFFF0ull) throw Error("wavelet clip writer: the clip would exceed 4 GiB");
  h.total_size = static_cast<std::uint32_t>(total);
  std::string out(reinterpret_cast<const char*>(&h), sizeof h);
  out += table;
  out += blocks;
  out.append(reinterpret_cast<const char*>(packed.annotation_section.data()), packed.annotation_section.size());
  out.append(reinterpret_cast<const char*>(packed.skeleton_section.data()), packed.skeleton_section.size());
  h.checksum = Crc32(out.data() + 16, out.size() - 16);
  std::memcpy(out.data(), &h, sizeof h);
  return out;
}

}  // namespace

std::string WriteWaveletClip(const WaveletClipContents& c, CompactWriterCache* cache) {
  const std::string skeleton_section = c.embed_skeleton ? WriteSkeletonSection(*c.skeleton, c.source_unit_in_metres) : std::string();
  const wclip::PackedClipTables tables = PackedTables(c, skeleton_section);
  switch (c.coding) {
    case ClipCoding::kRange: return WriteCompactClip(c, tables, cache);
    case ClipCoding::kResident: return ResidentFromPacked(WritePackedClip(c, tables));
    case ClipCoding::kPacked: break;
  }
  return WritePackedClip(c, tables);
}

std::string ResidentFromPacked(const std::string& packed) {
  WaveletClipFile file;
  if (std::string why = file.Assign({reinterpret_cast<const std::byte*>(packed.data()), packed.size()}, "packed clip"); !why.empty())
    throw Error("wavelet clip writer: " + why);
  std::string out;
  if (std::string why = BuildResidentClip(file.clip(), &out); !why.empty()) throw Error("wavelet clip writer: " + why);
  return out;
}

}  // namespace wavanim

#include "wavanim/runtime/compact_clip.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {

namespace {

using namespace wclip;

std::string Where(std::size_t offset, const std::string& what) { return "byte " + std::to_string(offset) + ": " + what; }

// A valid stream codes at most this many binary decisions per byte (each
// costs at least -log2(1 - 31/4096) = 0.011 bits: the models' clamp), so a
// block claiming more coefficients than this per byte is corrupt. It bounds
// the work a hostile file can ask for.
constexpr std::uint64_t kMaxCoefficientsPerByte = 1024;

}  // namespace

int CompactTables::SignalCount() const {
  int count = 0;
  for (const std::uint16_t k : kinds) count += std::popcount(k);
  return count;
}

int CompactTables::AnimatedSignalCount() const {
  int count = 0;
  for (const std::uint16_t k : animated_kinds) count += std::popcount(k);
  return count;
}

bool IsCompactClip(std::span<const std::byte> bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), kCompactMagic, 4) == 0;
}

std::string CompactClipReader::Parse(std::span<const std::byte> bytes) {
  *this = CompactClipReader(kept_coefficients_);
  const auto* base = reinterpret_cast<const std::uint8_t*>(bytes.data());
  if (bytes.size() < sizeof(CompactHeader)) return "file of " + std::to_string(bytes.size()) + " bytes is shorter than the 48-byte header";
  CompactHeader h;
  std::memcpy(&h, base, sizeof h);
  if (std::memcmp(h.magic, kCompactMagic, 4) != 0) return Where(0, "not a compact .wclip file (magic is not 'WCLZ')");
  if (h.byte_order != kByteOrderMark) return Where(6, "byte-order mark is not FF FE (big-endian or corrupt)");
  if (h.version != kCompactVersion)
    return Where(4, "compact format version " + std::to_string(h.version) + ", this runtime reads " + std::to_string(kCompactVersion));
  if (h.total_size != bytes.size())
    return Where(8, "header says " + std::to_string(h.total_size) + " bytes, the buffer holds " + std::to_string(bytes.size()) + " (truncated or padded)");
  if (Crc32(base + 16, h.total_size - 16) != h.checksum) return Where(12, "checksum mismatch (file is corrupt)");
  if (h.frame_count < 1 || h.frame_count > (1u << 24)) return Where(24, "frame count " + std::to_string(h.frame_count) + " is not in [1, 2^24]");
  if (!std::isfinite(h.sample_rate) || h.sample_rate <= 0.0f || h.sample_rate > 1.0e5f) return Where(28, "sample rate is not a positive finite number");
  if (h.joint_count < 1) return Where(32, "no joints");
  const int n = static_cast<int>(h.frame_count);
  const int max_levels = std::min(wavelet::LevelCount(n), kMaxSegments - 1);
  if (h.levels > max_levels) return Where(34, "level count " + std::to_string(h.levels) + " exceeds " + std::to_string(max_levels) + " for " + std::to_string(n) + " frames");
  if (h.flags & ~(kHasSkeleton | kHasFootCorrection | kHasAnnotations)) return Where(35, "unknown flags");
  if (((h.flags & kHasSkeleton) != 0) != (h.skeleton_size != 0)) return Where(40, "skeleton size disagrees with the skeleton flag");
  if (((h.flags & kHasAnnotations) != 0) != (h.annotation_size != 0)) return Where(44, "annotation size disagrees with the annotation flag");
  const std::uint64_t body = h.total_size - sizeof(CompactHeader);
  const std::uint64_t sections = std::uint64_t{h.skeleton_size} + h.annotation_size;
  if (h.table_size > body || sections > body - h.table_size)
    return Where(36, "table stream, annotation and skeleton sections (" + std::to_string(h.table_size) + " + " +
                         std::to_string(h.annotation_size) + " + " + std::to_string(h.skeleton_size) + " bytes) exceed the file");

  CompactTables t;
  rc::RangeDecoder table_decoder(base + sizeof(CompactHeader), h.table_size);
  if (!CodeCompactTables(table_decoder, t, h.joint_count, h.levels, (h.flags & kHasFootCorrection) != 0) || table_decoder.overrun())
    return Where(sizeof(CompactHeader), "table stream is corrupt");
  const std::uint32_t blocks_begin = sizeof(CompactHeader) + h.table_size;
  const std::uint64_t blocks_bytes = body - h.table_size - sections;
  std::uint64_t sum = 0;
  for (const std::uint32_t size : t.block_sizes) sum += size;
  if (sum != blocks_bytes)
    return Where(blocks_begin, "coefficient blocks of " + std::to_string(sum) + " bytes where the file leaves " + std::to_string(blocks_bytes));

  // The packed tables, in the order the packed writer lays them out.
  PackedClipTables& p = tables_;
  p.skeleton_hash = h.skeleton_hash;
  p.frame_count = h.frame_count;
  p.sample_rate = h.sample_rate;
  p.levels = h.levels;
  std::memcpy(p.segment_gain, t.segment_gain, sizeof p.segment_gain);
  if (t.SignalCount() > 0xFFFF) return Where(sizeof(CompactHeader), "more than 65535 signals");
  std::uint16_t animated = 0, constant = 0;
  for (int j = 0; j < h.joint_count; ++j) {
    JointEntry e{};
    e.first_signal = static_cast<std::uint16_t>(p.signals.size());
    e.signal_count = static_cast<std::uint8_t>(std::popcount(t.kinds[j]));
    e.rotation_source = t.rotation_source[j];
    p.joints.push_back(e);
    for (int k = 0; k < kSignalKindCount; ++k) {
      if (((t.kinds[j] >> k) & 1) == 0) continue;
      SignalEntry s{};
      s.kind = static_cast<std::uint8_t>(k);
      s.flags = ((t.animated_kinds[j] >> k) & 1) ? kAnimated : 0;
      s.index = s.flags ? animated++ : constant++;
      p.signals.push_back(s);
    }
  }
  p.constants = t.constants;
  for (std::size_t f = 0; f < t.foot_joints.size(); ++f) {
    FootEntry e{};
    e.joint = t.foot_joints[f];
    e.first_animated = animated + 3 * static_cast<std::uint32_t>(f);
    p.feet.push_back(e);
  }
  p.animated.resize(t.steps.size());
  for (std::size_t a = 0; a < t.steps.size(); ++a) p.animated[a].step = t.steps[a];
  if (h.skeleton_size) p.skeleton_section = bytes.subspan(h.total_size - h.skeleton_size, h.skeleton_size);
  if (h.annotation_size) p.annotation_section = bytes.subspan(h.total_size - sections, h.annotation_size);  // checked when expanded

  bytes_ = bytes;
  std::uint32_t at = blocks_begin;
  for (std::size_t b = 0; b < t.block_sizes.size(); ++b) {
    const std::uint64_t signals = std::min<std::uint64_t>(kBlockSignals, p.animated.size() - b * kBlockSignals);
    if (signals * h.frame_count > kMaxCoefficientsPerByte * (t.block_sizes[b] + 8ull))
      return Where(at, "coefficient block " + std::to_string(b) + " is too short for its " + std::to_string(signals * h.frame_count) + " coefficients");
    block_offset_.push_back(at);
    block_size_.push_back(t.block_sizes[b]);
    at += t.block_sizes[b];
  }

  // Widths and biases: the smallest that hold each signal's coefficients.
  int begin[kMaxSegments + 1];
  SegmentBegins(n, h.levels, begin);
  const bool keep = p.animated.size() * static_cast<std::size_t>(n) <= kept_coefficients_;
  if (keep) decoded_.resize(p.animated.size() * static_cast<std::size_t>(n));
  std::string error = DecodeSignals([&](std::size_t a, const std::int32_t* values) -> std::string {
    if (keep) std::memcpy(decoded_.data() + a * n, values, sizeof(std::int32_t) * n);
    AnimatedEntry& e = p.animated[a];
    for (int s = 0; s <= h.levels; ++s) {
      const int w = s == 0 ? ApproximationWidth(values, begin[1], &e.approximation_bias) : DetailWidth(values + begin[s], begin[s + 1] - begin[s]);
      if (w > kMaxWidth) return "animated signal " + std::to_string(a) + ": a coefficient exceeds the format's " + std::to_string(kMaxWidth) + "-bit width";
      e.width[s] = static_cast<std::uint8_t>(w);
    }
    return {};
  });
  if (!error.empty()) {
    *this = CompactClipReader(kept_coefficients_);
    return error;
  }
  if (std::string e = LayOutPackedClip(p, &layout_); !e.empty()) {
    *this = CompactClipReader(kept_coefficients_);
    return "its packed form: " + e;
  }
  return {};
}

template <typename Visit>
std::string CompactClipReader::DecodeSignals(Visit visit) const {
  const std::size_t n = tables_.frame_count, count = tables_.animated.size();
  int begin[kMaxSegments + 1];
  SegmentBegins(static_cast<int>(n), tables_.levels, begin);
  // The block's decoded signals, which its predictions may reference. A
  // block's size bounds its coefficient count (Parse), so this is bounded by
  // the file's size.
  std::vector<std::int32_t> block;
  for (std::size_t b = 0; b < block_offset_.size(); ++b) {
    const std::size_t first = b * kBlockSignals, last = std::min(count, first + kBlockSignals);
    block.resize((last - first) * n);
    auto values = [&](std::size_t a) { return block.data() + (a - first) * n; };
    rc::RangeDecoder decoder(reinterpret_cast<const std::uint8_t*>(bytes_.data()) + block_offset_[b], block_size_[b]);
    CoefficientModels models;
    for (std::size_t a = first; a < last; ++a) {
      SegmentPrediction prediction[kMaxSegments];
      if (!CodeCoefficients(decoder, models, values(a), begin, tables_.levels + 1, prediction, static_cast<int>(a - first),
                            [&](int d) -> const std::int32_t* { return values(a - static_cast<std::size_t>(d)); }) ||
          decoder.overrun())
        return Where(block_offset_[b], "coefficient block " + std::to_string(b) + " is corrupt (animated signal " + std::to_string(a) + ")");
      if (std::string e = visit(a, values(a)); !e.empty()) return Where(block_offset_[b], e);
    }
  }
  return {};
}

std::string CompactClipReader::Expand(std::span<std::byte> out) const {
  if (bytes_.empty()) return "no compact clip has been parsed";
  if (out.size() != expanded_size() || reinterpret_cast<std::uintptr_t>(out.data()) % kAlignment)
    return "the output buffer has the wrong size or alignment";
  auto* file = reinterpret_cast<std::uint8_t*>(out.data());
  std::memset(file, 0, out.size());
  WritePackedClipTables(tables_, layout_, file);
  auto write_lanes = [&](std::size_t a, const std::int32_t* values) -> std::string {
    if (!WriteSignalLanes(layout_.planes, tables_.animated, static_cast<int>(a), layout_.segment_begin, values, layout_.payload(file)))
      return "animated signal " + std::to_string(a) + ": a decoded value does not fit its width";
    return {};
  };
  const bool kept = !decoded_.empty() || tables_.animated.empty();  // Parse kept every coefficient
  if (kept) {
    for (std::size_t a = 0; a < tables_.animated.size(); ++a)
      if (std::string error = write_lanes(a, decoded_.data() + a * tables_.frame_count); !error.empty()) return error;
  } else if (std::string error = DecodeSignals(write_lanes); !error.empty()) {
    return error;
  }
  SealPackedClip(file);
  return {};
}

}  // namespace wavanim

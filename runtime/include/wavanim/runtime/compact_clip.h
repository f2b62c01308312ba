// The compact .wclip (docs/format.md#compact): the range-coded file a bake
// writes by default, expanded on load into the packed form the samplers read
// (wavelet_clip.h). Everything but the 48-byte header is range coded: a table
// stream (segment gains, per joint its rotation source and which signals it
// has, constants, steps, feet, block sizes), then one coefficient stream per
// block of 48 animated signals. What the packed tables hold beyond that —
// offsets, approximation biases, coefficient widths, the plane layout — is
// derived on expansion, so the packed form of a compact file is byte for byte
// the file a packed bake of the same clip writes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wavanim/runtime/coefficient_coding.h"
#include "wavanim/runtime/packed_clip_builder.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

// The contents of the table stream.
struct CompactTables {
  float segment_gain[wclip::kMaxSegments] = {1, 1, 1, 1, 1, 1, 1, 1};
  std::vector<std::uint8_t> rotation_source;  // per joint (wclip::RotationSource)
  std::vector<std::uint16_t> kinds;           // per joint: bit k = it has a signal of kind k
  std::vector<std::uint16_t> animated_kinds;  // per joint: bit k = that signal is animated
  std::vector<float> constants;               // the non-animated signals, in signal order
  // Encoder input: the power-of-two grid each constant was rounded to (its
  // exponent; GridExponent), or none (empty). Not stored; a decoder leaves it.
  std::vector<int> constant_grid;
  std::vector<std::uint16_t> foot_joints;
  std::vector<float> steps;                   // the animated signals in signal order, then 3 per foot
  std::vector<std::uint32_t> block_sizes;     // bytes of each block's coefficient stream

  int SignalCount() const;
  int AnimatedSignalCount() const;  // animated entries that are signals (not foot corrections)
};

// Codes the table stream (encoder: from t; decoder: into t). With a decoder,
// t's vectors are sized from what has been decoded; an encoder's t must be
// consistent (the writer checks). False when a decoder meets an impossible
// value (a count out of range, a float that is not finite).
template <typename Coder>
bool CodeCompactTables(Coder& coder, CompactTables& t, int joint_count, int levels, bool has_feet) {
  struct Models {
    FloatModels gain;
    rc::AdaptiveBit not_rest, rotation_vector;
    rc::AdaptiveBit present[3][wclip::kSignalKindCount], animated[wclip::kSignalKindCount];
    GridFloatModels constant[4];  // by kind group: translation, Euler, rotation vector, scale
    RepeatModels constant_repeat[4];
    IntegerModels count, foot, block;
    FloatModels step;
    RepeatModels step_repeat;
  } m;
  for (int s = 0; s <= levels; ++s)
    if (!CodeFloat(coder, m.gain, t.segment_gain[s], &t.segment_gain[s])) return false;
  t.rotation_source.resize(joint_count), t.kinds.resize(joint_count), t.animated_kinds.resize(joint_count);
  for (int j = 0; j < joint_count; ++j) {
    std::uint8_t source = 0;
    if (coder.Bit(m.not_rest, t.rotation_source[j] != 0))
      source = coder.Bit(m.rotation_vector, t.rotation_source[j] == 2) ? 2 : 1;
    t.rotation_source[j] = source;
    std::uint16_t kinds = 0, animated = 0;
    for (int k = 0; k < wclip::kSignalKindCount; ++k) {
      if (!coder.Bit(m.present[source][k], (t.kinds[j] >> k) & 1)) continue;
      kinds |= static_cast<std::uint16_t>(1 << k);
      if (coder.Bit(m.animated[k], (t.animated_kinds[j] >> k) & 1)) animated |= static_cast<std::uint16_t>(1 << k);
    }
    t.kinds[j] = kinds, t.animated_kinds[j] = animated;
  }
  // Constants in signal order (joint, then kind), each a repeat of an
  // earlier constant of its kind or a grid float.
  int constant = 0;
  t.constants.resize(t.SignalCount() - t.AnimatedSignalCount());
  std::vector<float> of_kind[wclip::kSignalKindCount];
  for (int j = 0; j < joint_count; ++j)
    for (int k = 0; k < wclip::kSignalKindCount; ++k)
      if (((t.kinds[j] & ~t.animated_kinds[j]) >> k) & 1) {
        const int hint = constant < static_cast<int>(t.constant_grid.size()) ? t.constant_grid[constant] : kNoGridHint;
        std::vector<float>& earlier = of_kind[k];
        float& value = t.constants[constant];
        if (!CodeRepeatable(coder, m.constant_repeat[k / 3], earlier.data(), static_cast<int>(earlier.size()), value, &value,
                            [&](float in, float* out) { return CodeGridFloat(coder, m.constant[k / 3], in, hint, out); }))
          return false;
        earlier.push_back(value);
        ++constant;
      }
  std::int64_t value;
  if (has_feet) {
    if (!CodeSigned(coder, m.count, static_cast<std::int64_t>(t.foot_joints.size()), &value) || value < 1 || value > joint_count) return false;
    t.foot_joints.resize(static_cast<std::size_t>(value));
    for (std::uint16_t& f : t.foot_joints) {
      if (!CodeSigned(coder, m.foot, f, &value) || value < 0 || value >= joint_count) return false;
      f = static_cast<std::uint16_t>(value);
    }
  } else {
    t.foot_joints.clear();
  }
  const std::size_t animated = static_cast<std::size_t>(t.AnimatedSignalCount()) + 3 * t.foot_joints.size();
  if (animated > 0xFFFF) return false;
  t.steps.resize(animated);
  for (std::size_t a = 0; a < animated; ++a) {
    float& step = t.steps[a];
    if (!CodeRepeatable(coder, m.step_repeat, t.steps.data(), static_cast<int>(a), step, &step,
                        [&](float in, float* out) { return CodeFloat(coder, m.step, in, out); }) ||
        !(step > 0.0f))
      return false;
  }
  t.block_sizes.resize((animated + wclip::kBlockSignals - 1) / wclip::kBlockSignals);
  for (std::uint32_t& size : t.block_sizes) {
    if (!CodeSigned(coder, m.block, size, &value) || value < 0) return false;
    size = static_cast<std::uint32_t>(value);
  }
  return true;
}

// True when the bytes start with the compact form's magic.
bool IsCompactClip(std::span<const std::byte> bytes);

// Reads a compact clip and expands it to the packed form. Not for the
// per-frame path (allocates).
class CompactClipReader {
 public:
  // Parse keeps the decoded coefficients for Expand when they number at most
  // `kept_coefficients` (64 MB by default); beyond, Expand decodes them again.
  explicit CompactClipReader(std::size_t kept_coefficients = std::size_t{1} << 24) : kept_coefficients_(kept_coefficients) {}

  // Validates the header and checksum, decodes the tables and every
  // coefficient stream (for the widths of the packed form). Empty on success,
  // else what is wrong and where ("byte N: ..."). `bytes` must outlive the reader.
  std::string Parse(std::span<const std::byte> bytes);
  // Bytes of the packed form.
  std::size_t expanded_size() const { return layout_.header.total_size; }
  // Writes the packed form into `out` (16-byte aligned, expanded_size()
  // bytes); WaveletClip::Load then validates it like any packed clip.
  std::string Expand(std::span<std::byte> out) const;

 private:
  // Decodes every block's signals in order; calls visit(a, q) for each.
  template <typename Visit>
  std::string DecodeSignals(Visit visit) const;

  std::span<const std::byte> bytes_;
  wclip::PackedClipTables tables_;
  wclip::PackedClipLayout layout_;
  std::vector<std::uint32_t> block_offset_;
  std::vector<std::uint32_t> block_size_;
  std::size_t kept_coefficients_;
  std::vector<std::int32_t> decoded_;  // kept by Parse, signal after signal (or empty)
};

}  // namespace wavanim

#include "resident_decode.h"

#include <algorithm>

namespace wavanim::detail {

namespace {

using namespace wclip;

static_assert(kResidentBlockFrames == 8, "the prediction below divides by 2K with a shift");

// ResidentPrediction for a whole block (len = K): the division is a shift.
inline std::int64_t FullBlockPrediction(std::int64_t d, int j) { return (2 * d * j + kResidentBlockFrames) >> 4; }

inline std::int64_t Prediction(std::int64_t d, int j, int len) {
  return len == kResidentBlockFrames ? FullBlockPrediction(d, j) : ResidentPrediction(d, j, len);
}

// The block holding frame f and f's place in it (j = len only for the last frame).
inline int BlockOf(const ResidentLayout& l, int frame) {
  return std::min(frame / static_cast<int>(l.block_frames), static_cast<int>(l.block_count) - 1);
}

inline void Prefetch(const void* p) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

inline void PrefetchRange(const void* p, std::size_t bytes) {
  const auto* c = static_cast<const char*>(p);
  for (std::size_t b = 0; b < bytes; b += 64) Prefetch(c + b);
}

}  // namespace

void PrefetchResidentFrames(const WaveletClip& clip, int frame, bool keys_only) {
  const ResidentLayout& l = clip.resident_layout();
  const std::uint8_t* payload = clip.payload();
  const std::size_t signals = clip.animated_count();
  PrefetchRange(payload + l.signal_offset, sizeof(ResidentSignal) * signals);
  if (l.block_count == 0) {
    PrefetchRange(payload + l.key_offset, (l.key_row_bits + 7) / 8);
    return;
  }
  const int b = BlockOf(l, frame);
  PrefetchRange(payload + l.key_offset + static_cast<std::uint64_t>(b) * l.key_row_bits / 8, (2 * std::uint64_t{l.key_row_bits} + 15) / 8);
  if (keys_only) return;
  const auto* table = reinterpret_cast<const std::uint32_t*>(payload + l.block_table_offset);
  Prefetch(table + b);
  PrefetchRange(payload + table[b], table[b + 1] - table[b]);
}

void DecodeResidentFrames(const WaveletClip& clip, int frame, const std::uint8_t* selected, bool keys_only, float* v0, float* v1) {
  const ResidentLayout& l = clip.resident_layout();
  const std::uint8_t* payload = clip.payload();
  const auto* records = reinterpret_cast<const ResidentSignal*>(payload + l.signal_offset);
  const std::uint8_t* keys = payload + l.key_offset;
  const int signals = static_cast<int>(clip.animated_count());
  if (l.block_count == 0) {  // one frame: the keys are the clip
    for (int a = 0; a < signals; ++a) {
      if (!selected[a]) continue;
      const ResidentSignal& r = records[a];
      v0[a] = r.scale * static_cast<float>(r.key_minimum + std::int64_t{ReadUnsignedBits(keys, r.key_bit, r.key_width)});
      if (v1) v1[a] = v0[a];
    }
    return;
  }
  const int n = clip.frame_count();
  const int b = BlockOf(l, frame);
  const int first = ResidentKeyFrame(b, n, static_cast<int>(l.block_frames));
  const int len = ResidentBlockLength(l, b, n);
  const int j0 = frame - first, j1 = j0 + 1;  // j0 in [0, len]; j0 = len only at the last frame, alone
  const std::uint64_t row0 = std::uint64_t{static_cast<std::uint32_t>(b)} * l.key_row_bits, row1 = row0 + l.key_row_bits;
  const auto* table = reinterpret_cast<const std::uint32_t*>(payload + l.block_table_offset);
  const std::uint8_t* block = keys_only ? nullptr : payload + table[b];
  const int interior = len - 1;
  std::uint64_t bit = std::uint64_t{WidthCodeBytes(static_cast<std::uint32_t>(signals))} * 8;
  for (int a = 0; a < signals; ++a) {
    const ResidentSignal& r = records[a];
    const int width = keys_only ? 0 : r.width_base + WidthCode(block, a);
    if (selected[a]) {
      const std::int64_t k0 = ReadUnsignedBits(keys, row0 + r.key_bit, r.key_width);
      const std::int64_t k1 = ReadUnsignedBits(keys, row1 + r.key_bit, r.key_width);
      const std::int64_t d = k1 - k0;
      std::int64_t u0 = k0;
      if (j0 == len) u0 = k1;
      else if (j0 > 0) u0 += Prediction(d, j0, len) + (width ? ReadSignedBits(block, bit + std::uint64_t(j0 - 1) * width, width) : 0);
      v0[a] = r.scale * static_cast<float>(r.key_minimum + u0);
      if (v1) {
        std::int64_t u1 = k1;
        if (j1 < len) u1 = k0 + Prediction(d, j1, len) + (width ? ReadSignedBits(block, bit + std::uint64_t(j0) * width, width) : 0);
        v1[a] = r.scale * static_cast<float>(r.key_minimum + u1);
      }
    }
    bit += static_cast<std::uint64_t>(interior) * width;
  }
}

}  // namespace wavanim::detail

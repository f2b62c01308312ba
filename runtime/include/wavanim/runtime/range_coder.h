// Adaptive binary range coding (docs/format.md#entropy-coding), the LZMA
// construction: 32-bit range, 12-bit probabilities, carry propagation through
// a cached byte. Each probability adapts at a rate that starts fast and slows
// down (shift 1 + min(uses, 4)), so short streams learn quickly.
//
// The encoder lives in the baker (bake/codec/range_encoder.h); the decoder is
// here because loading a compact (range-coded) clip expands it. The two share the
// model (AdaptiveBit) and the binarisation (coefficient_coding.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace wavanim::rc {

inline constexpr int kProbabilityBits = 12;
inline constexpr std::uint32_t kOne = 1u << kProbabilityBits;
inline constexpr std::uint32_t kTop = 1u << 24;

// P(bit = 0) in units of 2^-12, and how often it has been used.
struct AdaptiveBit {
  std::uint16_t p0 = kOne / 2;
  std::uint8_t uses = 0;

  void Update(int bit) {
    const int shift = 1 + (uses < 4 ? uses : 4);
    if (uses < 255) ++uses;
    if (bit) p0 = static_cast<std::uint16_t>(p0 - (p0 >> shift));
    else p0 = static_cast<std::uint16_t>(p0 + ((kOne - p0) >> shift));
    // Keep both symbols codable.
    if (p0 < 31) p0 = 31;
    if (p0 > kOne - 31) p0 = static_cast<std::uint16_t>(kOne - 31);
  }
};

class RangeDecoder {
 public:
  // Reads [data, data + size). Reading past the end yields zero bytes and
  // sets overrun(); a caller rejects the stream then.
  RangeDecoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | Next();  // the encoder drops LZMA's leading zero byte
  }
  int Bit(AdaptiveBit& m, int /*unused: the encoder's bit*/ = 0) {
    const std::uint32_t bound = (range_ >> kProbabilityBits) * m.p0;
    int bit;
    if (code_ < bound) {
      range_ = bound;
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 1;
    }
    m.Update(bit);
    Normalise();
    return bit;
  }
  // A bit with probability 1/2 and no model.
  int Direct(int /*unused*/ = 0) {
    range_ >>= 1;
    int bit = 0;
    if (code_ >= range_) {
      code_ -= range_;
      bit = 1;
    }
    Normalise();
    return bit;
  }
  bool overrun() const { return overrun_; }
  std::size_t position() const { return pos_; }

 private:
  std::uint32_t Next() {
    if (pos_ < size_) return data_[pos_++];
    overrun_ = true;
    return 0;
  }
  void Normalise() {
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | Next();
    }
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::uint32_t code_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  bool overrun_ = false;
};

}  // namespace wavanim::rc

// The range encoder matching rc::RangeDecoder (runtime/range_coder.h).
#pragma once

#include <cstdint>
#include <string>

#include "wavanim/runtime/range_coder.h"

namespace wavanim::rc {

class RangeEncoder {
 public:
  int Bit(AdaptiveBit& m, int bit) {
    const std::uint32_t bound = (range_ >> kProbabilityBits) * m.p0;
    if (bit == 0) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    m.Update(bit);
    Normalise();
    return bit;
  }
  int Direct(int bit) {
    range_ >>= 1;
    if (bit) low_ += range_;
    Normalise();
    return bit;
  }
  // Flushes and returns the coded bytes; the encoder is spent.
  std::string Finish() {
    for (int i = 0; i < 5; ++i) ShiftLow();
    return std::move(out_);
  }

 private:
  void Normalise() {
    while (range_ < kTop) {
      range_ <<= 8;
      ShiftLow();
    }
  }
  // Emits the top byte of low, holding back 0xFF bytes until a carry is known.
  void ShiftLow() {
    if (static_cast<std::uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const std::uint8_t carry = static_cast<std::uint8_t>(low_ >> 32);
      std::uint8_t temp = cache_;
      do {
        if (!first_) out_.push_back(static_cast<char>(static_cast<std::uint8_t>(temp + carry)));
        first_ = false;
        temp = 0xFF;
      } while (--cache_size_ != 0);
      cache_ = static_cast<std::uint8_t>(low_ >> 24);
    }
    ++cache_size_;
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint8_t cache_ = 0;
  std::uint64_t cache_size_ = 1;
  bool first_ = true;
  std::string out_;
};

}  // namespace wavanim::rc

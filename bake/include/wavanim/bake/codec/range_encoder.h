// The range encoder matching rc::RangeDecoder (runtime/range_coder.h).
#pragma once

#include <cstddef>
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
  // The coder's state between two decisions, and how many bytes it had
  // written. The bytes written are final (a carry reaches only the bytes it
  // still holds back), so the state and that prefix of the finished stream
  // resume the coding from that point (Restore).
  struct State {
    std::uint64_t low, cache_size;
    std::uint32_t range;
    std::uint8_t cache;
    bool first;
    std::size_t written;
  };
  State Save() const { return {low_, cache_size_, range_, cache_, first_, out_.size()}; }
  // `stream`: the finished stream of a coding that passed through `s`.
  void Restore(const State& s, const std::string& stream) {
    low_ = s.low, cache_size_ = s.cache_size, range_ = s.range, cache_ = s.cache, first_ = s.first;
    out_.assign(stream, 0, s.written);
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

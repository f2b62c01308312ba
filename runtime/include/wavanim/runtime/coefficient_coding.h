// Binarisation of one signal's quantised coefficients for the range coder
// (docs/format.md#entropy-coding). Written once as a template over the coder,
// so the encoder (bake) and the decoder (runtime) cannot disagree: with the
// encoder, Bit(model, b) codes b and returns it; with the decoder it ignores
// b and returns the decoded bit.
//
// Per segment s (0 = approximation, coded as differences of consecutive
// values; s >= 1 details), per coefficient v with neighbourhood class
// c = class of the previous value of the segment (0: zero, 1: |v| <= 2, 2: more).
// (Tried and measured worse on the ACL and CMU clips: a class from the parent
// coefficient of the coarser level — more model learning than it saved — and
// linear extrapolation instead of differences for the approximation.)
//   zero flag               model zero[s][c]
//   sign                    model sign[s]
//   k = bit length of |v|   unary: "k > i" with model length[s][c][min(i, 15)], i = 1, 2, ...
//   the bit below the top   model mantissa[s][min(k, 15)]
//   the remaining k - 2 bits  direct
#pragma once

#include <cstdint>

#include "wavanim/runtime/range_coder.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

struct CoefficientModels {
  static constexpr int kClasses = 3, kLengths = 16;
  rc::AdaptiveBit zero[wclip::kMaxSegments][kClasses];
  rc::AdaptiveBit sign[wclip::kMaxSegments];
  rc::AdaptiveBit length[wclip::kMaxSegments][kClasses][kLengths];
  rc::AdaptiveBit mantissa[wclip::kMaxSegments][kLengths];
};

// Codes (or decodes into) q[begin[s] .. begin[s + 1]) for s in [0, segments).
// Values are limited to |v| < 2^30; a decoder that meets a longer length stops
// and returns false.
template <typename Coder>
bool CodeCoefficients(Coder& coder, std::int32_t* q, const int* begin, int segments) {
  CoefficientModels m;
  for (int s = 0; s < segments; ++s) {
    int cls = 0;
    std::int64_t previous = 0;  // approximation: the previous value, for differences
    for (int i = begin[s]; i < begin[s + 1]; ++i) {
      const std::int64_t actual = s == 0 ? static_cast<std::int64_t>(q[i]) - previous : q[i];
      const std::uint32_t magnitude_in = static_cast<std::uint32_t>(actual < 0 ? -actual : actual);
      std::int64_t v = 0;
      if (coder.Bit(m.zero[s][cls], magnitude_in != 0)) {
        const int negative = coder.Bit(m.sign[s], actual < 0);
        int k_in = 0;
        for (std::uint32_t x = magnitude_in; x; x >>= 1) ++k_in;
        int k = 1;
        while (coder.Bit(m.length[s][cls][k < CoefficientModels::kLengths ? k : CoefficientModels::kLengths - 1], k < k_in)) {
          if (++k > 30) return false;
        }
        std::uint32_t magnitude = 1;
        if (k >= 2) {
          const int top = k - 2;
          magnitude = (magnitude << 1) | static_cast<std::uint32_t>(coder.Bit(m.mantissa[s][k < CoefficientModels::kLengths ? k : CoefficientModels::kLengths - 1], (magnitude_in >> top) & 1u));
          for (int b = top - 1; b >= 0; --b) magnitude = (magnitude << 1) | static_cast<std::uint32_t>(coder.Direct((magnitude_in >> b) & 1u));
        }
        v = negative ? -static_cast<std::int64_t>(magnitude) : magnitude;
        cls = magnitude <= 2 ? 1 : 2;
      } else {
        cls = 0;
      }
      const std::int64_t value = s == 0 ? previous + v : v;
      if (value < INT32_MIN || value > INT32_MAX) return false;
      q[i] = static_cast<std::int32_t>(value);
      if (s == 0) previous = value;
    }
  }
  return true;
}

}  // namespace wavanim

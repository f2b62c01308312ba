// Binarisation of integers, floats and a signal's quantised coefficients for
// the range coder (docs/format.md#compact). Written once as templates over the
// coder, so the encoder (bake) and the decoder (runtime) cannot disagree: with
// the encoder, Bit(model, b) codes b and returns it; with the decoder it
// ignores b and returns the decoded bit.
//
// A magnitude v >= 1 is coded as its bit length k in unary ("k > i" with
// model length[min(i, 15)], i = 1, 2, ...), the bit below the leading one with
// model mantissa[min(k, 15)], and the k - 2 lower bits direct.
//
// Coefficients: per segment s (0 = approximation, coded as differences of
// consecutive values; s >= 1 details), per coefficient v with neighbourhood
// class c = class of the previous value of the segment (0: zero, 1: |v| <= 2,
// 2: more):
//   zero flag               model zero[s][c]
//   sign                    model sign[s]
//   |v|                     the magnitude code with length[s][c][.], mantissa[s][.]
// The models live as long as the caller keeps them: a compact clip codes the
// signals of a block of 16 one after another with one set (they share what
// the models learn; fresh models per signal cost 5 % more on the ACL clips).
// (Tried and measured worse on the ACL and CMU clips: a class from the parent
// coefficient of the coarser level — more model learning than it saved — and
// linear extrapolation instead of differences for the approximation.)
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "wavanim/runtime/range_coder.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

inline constexpr int kMagnitudeLengths = 16;
inline constexpr int kMaxMagnitudeBits = 30;  // |v| < 2^30

// Codes magnitude `in` >= 1 (ignored by a decoder) and returns it; false when
// a decoder meets a length beyond kMaxMagnitudeBits.
template <typename Coder>
bool CodeMagnitude(Coder& coder, rc::AdaptiveBit* length, rc::AdaptiveBit* mantissa, std::uint32_t in, std::uint32_t* out) {
  int k_in = 0;
  for (std::uint32_t x = in; x; x >>= 1) ++k_in;
  int k = 1;
  while (coder.Bit(length[k < kMagnitudeLengths ? k : kMagnitudeLengths - 1], k < k_in)) {
    if (++k > kMaxMagnitudeBits) return false;
  }
  std::uint32_t magnitude = 1;
  if (k >= 2) {
    const int top = k - 2;
    magnitude = (magnitude << 1) | static_cast<std::uint32_t>(coder.Bit(mantissa[k < kMagnitudeLengths ? k : kMagnitudeLengths - 1], (in >> top) & 1u));
    for (int b = top - 1; b >= 0; --b) magnitude = (magnitude << 1) | static_cast<std::uint32_t>(coder.Direct((in >> b) & 1u));
  }
  *out = magnitude;
  return true;
}

// Models of one kind of integer (a context).
struct IntegerModels {
  rc::AdaptiveBit zero, sign;
  rc::AdaptiveBit length[kMagnitudeLengths], mantissa[kMagnitudeLengths];
};

// A signed integer with |v| < 2^30: zero flag, sign, magnitude.
template <typename Coder>
bool CodeSigned(Coder& coder, IntegerModels& m, std::int64_t in, std::int64_t* out) {
  const std::uint32_t magnitude_in = static_cast<std::uint32_t>(in < 0 ? -in : in);
  *out = 0;
  if (!coder.Bit(m.zero, magnitude_in != 0)) return true;
  const int negative = coder.Bit(m.sign, in < 0);
  std::uint32_t magnitude;
  if (!CodeMagnitude(coder, m.length, m.mantissa, magnitude_in, &magnitude)) return false;
  *out = negative ? -static_cast<std::int64_t>(magnitude) : magnitude;
  return true;
}

// A finite float as q · 2^e with q odd (or 0): zero flag, sign, e as a
// difference from the previous e of the same context, (|q| - 1) / 2. Lossless
// for every finite float but −0 (coded as +0); cheap for values on a coarse
// grid (a constant rounded to its tolerance, a step with few significant bits).
struct FloatModels {
  rc::AdaptiveBit zero, sign;
  IntegerModels exponent, odd;
  std::int64_t previous_exponent = 0;
};

template <typename Coder>
bool CodeFloat(Coder& coder, FloatModels& m, float in, float* out) {
  std::int64_t e_in = 0, q_in = 0;  // |in| = q_in · 2^e_in
  if (in != 0.0f && std::isfinite(in)) {
    int exponent;
    const float fraction = std::frexp(std::abs(in), &exponent);  // |in| = fraction · 2^exponent, fraction in [0.5, 1)
    q_in = static_cast<std::int64_t>(std::ldexp(fraction, 24));   // exact: 24 significant bits
    e_in = exponent - 24;
    while ((q_in & 1) == 0) q_in >>= 1, ++e_in;
  }
  *out = 0.0f;
  if (!coder.Bit(m.zero, q_in != 0)) return true;
  const int negative = coder.Bit(m.sign, in < 0);
  std::int64_t delta, half;
  if (!CodeSigned(coder, m.exponent, e_in - m.previous_exponent, &delta)) return false;
  if (!CodeSigned(coder, m.odd, (q_in - 1) / 2, &half) || half < 0 || half >= (1 << 23)) return false;
  const std::int64_t e = m.previous_exponent + delta;
  if (e < -200 || e > 200) return false;
  m.previous_exponent = e;
  const float magnitude = std::ldexp(static_cast<float>(2 * half + 1), static_cast<int>(e));
  if (!std::isfinite(magnitude)) return false;
  *out = negative ? -magnitude : magnitude;
  return true;
}

struct CoefficientModels {
  static constexpr int kClasses = 3;
  rc::AdaptiveBit zero[wclip::kMaxSegments][kClasses];
  rc::AdaptiveBit sign[wclip::kMaxSegments];
  rc::AdaptiveBit length[wclip::kMaxSegments][kClasses][kMagnitudeLengths];
  rc::AdaptiveBit mantissa[wclip::kMaxSegments][kMagnitudeLengths];
};

// Codes (or decodes into) q[begin[s] .. begin[s + 1]) for s in [0, segments).
// Values are limited to |v| < 2^30 (approximation differences too); a decoder
// that meets a longer length or a value beyond 32 bits stops and returns false.
template <typename Coder>
bool CodeCoefficients(Coder& coder, CoefficientModels& m, std::int32_t* q, const int* begin, int segments) {
  for (int s = 0; s < segments; ++s) {
    int cls = 0;
    std::int64_t previous = 0;  // approximation: the previous value, for differences
    for (int i = begin[s]; i < begin[s + 1]; ++i) {
      const std::int64_t actual = s == 0 ? static_cast<std::int64_t>(q[i]) - previous : q[i];
      const std::uint32_t magnitude_in = static_cast<std::uint32_t>(actual < 0 ? -actual : actual);
      std::int64_t v = 0;
      if (coder.Bit(m.zero[s][cls], magnitude_in != 0)) {
        const int negative = coder.Bit(m.sign[s], actual < 0);
        std::uint32_t magnitude;
        if (!CodeMagnitude(coder, m.length[s][cls], m.mantissa[s], magnitude_in, &magnitude)) return false;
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

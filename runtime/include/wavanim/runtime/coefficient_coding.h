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
// Coefficients: per signal, per segment s (0 = approximation, coded as
// differences of consecutive values; s >= 1 details): the segment's
// prediction (a flag, then the reference's distance and the weight, below),
// then per value v (minus its prediction) with neighbourhood class c = the
// bit length of the mean magnitude of the three values before it, at most 8,
// and p = the previous value's sign (0 zero or none, 1 positive, 2 negative):
//   zero flag               model zero[s][c]
//   sign                    model sign[s][p]
//   |v|                     the magnitude code with length[s][c][.], mantissa[s][.]
// The models live as long as the caller keeps them: a compact clip codes the
// signals of a block of 48 one after another with one set (they share what
// the models learn; fresh models per signal cost 5 % more on the ACL clips).
// Measured on the six long ACL clips (bytes at ACL's error, each step
// against the one before): prediction from an earlier signal -11 %, the
// 9-class context -1 % (against a 3-class one: zero, |v| <= 2, more),
// blocks of 48 with references inside the block against blocks of 16 with
// references up to 16 signals back -1 %, the sign context -0.4 % (CMU AMC
// clips at 0.01 cm: -1.6 %).
// (Tried and measured worse or no better on the ACL and CMU clips: a class
// from the parent coefficient of the coarser level — more model learning than
// it saved —, linear extrapolation instead of differences for the
// approximation, a model for the second bit below the leading one, slower
// probability adaptation or two mixed rates (simulated), references shifted
// by a frame (simulated), classes from the reference's magnitudes
// (simulated). A second reference saved 0.7 % in a simulation: not done.)
#pragma once

#include <algorithm>
#include <bit>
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

// A finite float on a power-of-two grid: x = ±m · 2^g, m >= 1 (x = 0: the
// zero flag alone), g coded as a difference from the previous g of the same
// context. The encoder picks g from `grid_hint` (the grid the baker rounded
// the value to) when x lies on it, else the finest exponent of x: unlike
// CodeFloat's odd mantissa, values on one grid then share g, and the
// exponent costs almost nothing (docs/format.md#entropy-coding).
struct GridFloatModels {
  rc::AdaptiveBit zero, sign;
  IntegerModels exponent;
  rc::AdaptiveBit length[kMagnitudeLengths], mantissa[kMagnitudeLengths];
  std::int64_t previous_exponent = 0;
};

// A grid hint that no float lies on: code the value as any float.
inline constexpr int kNoGridHint = 1000;

// The exponent an encoder codes x with: the hint when x is a multiple of
// 2^hint with |x| / 2^hint < 2^24, else the exponent of x's lowest set bit.
inline int GridExponent(float x, int grid_hint) {
  if (x == 0.0f || !std::isfinite(x)) return 0;
  int exponent;
  const float fraction = std::frexp(std::abs(x), &exponent);
  std::int64_t q = static_cast<std::int64_t>(std::ldexp(fraction, 24));  // |x| = q · 2^(exponent - 24)
  int e = exponent - 24;
  while ((q & 1) == 0) q >>= 1, ++e;
  const int top = exponent;  // |x| < 2^top
  return grid_hint <= e && top - grid_hint <= 24 ? grid_hint : e;
}

template <typename Coder>
bool CodeGridFloat(Coder& coder, GridFloatModels& m, float in, int grid_hint, float* out) {
  const int g_in = GridExponent(in, grid_hint);
  const std::uint32_t m_in = in == 0.0f || !std::isfinite(in) ? 0u : static_cast<std::uint32_t>(std::ldexp(std::abs(in), -g_in));
  *out = 0.0f;
  if (!coder.Bit(m.zero, m_in != 0)) return true;
  const int negative = coder.Bit(m.sign, in < 0);
  std::int64_t delta;
  if (!CodeSigned(coder, m.exponent, g_in - m.previous_exponent, &delta)) return false;
  const std::int64_t g = m.previous_exponent + delta;
  if (g < -200 || g > 200) return false;
  m.previous_exponent = g;
  std::uint32_t magnitude;
  if (!CodeMagnitude(coder, m.length, m.mantissa, m_in, &magnitude) || magnitude >= (1u << 24)) return false;
  const float x = std::ldexp(static_cast<float>(magnitude), static_cast<int>(g));
  if (!std::isfinite(x) || x == 0.0f) return false;
  *out = negative ? -x : x;
  return true;
}

// A value of a list that may repeat the magnitude of an earlier one: the
// constants of a mirrored limb (the same offsets, some components negated),
// the equal steps of a joint's three signals. Bit "repeat" (nonzero values
// only, with an earlier one to repeat); if set, bit "the distance of the last
// repeat" or else the distance d - 1 (the value repeated is earlier[count - d]),
// then bit "negated"; otherwise the value itself, by `code_new`. The encoder
// repeats the last distance when it matches, else the nearest match.
struct RepeatModels {
  rc::AdaptiveBit repeat, same_distance, negated;
  IntegerModels distance;
  int last_distance = 0;
};

// earlier[0 .. count): the list so far (the caller appends each value).
// code_new(in, out) codes a value that is not a repeat.
template <typename Coder, typename CodeNew>
bool CodeRepeatable(Coder& coder, RepeatModels& m, const float* earlier, int count, float in, float* out, CodeNew code_new) {
  int match = 0;  // encoder: the distance of an earlier value of the same magnitude
  if (in != 0.0f && std::isfinite(in)) {
    const float magnitude = std::abs(in);
    if (m.last_distance >= 1 && m.last_distance <= count && std::abs(earlier[count - m.last_distance]) == magnitude) {
      match = m.last_distance;
    } else {
      for (int d = 1; d <= count && !match; ++d)
        if (std::abs(earlier[count - d]) == magnitude) match = d;
    }
  }
  if (count == 0 || !coder.Bit(m.repeat, match != 0)) return code_new(in, out);
  int d = m.last_distance;
  if (m.last_distance < 1 || m.last_distance > count || !coder.Bit(m.same_distance, match == m.last_distance)) {
    std::int64_t coded;
    if (!CodeSigned(coder, m.distance, match - 1, &coded) || coded < 0 || coded >= count) return false;
    d = static_cast<int>(coded) + 1;
  }
  const float magnitude = std::abs(earlier[count - d]);
  if (magnitude == 0.0f) return false;  // only nonzero values repeat
  m.last_distance = d;
  *out = coder.Bit(m.negated, in < 0) ? -magnitude : magnitude;
  return true;
}

// Prediction of a segment from an earlier signal's (docs/format.md#prediction).
// Signals of one skeleton move together — the x, y, z of a joint's rotation,
// a spine's joints — so a segment's series (approximation differences, or the
// detail values) is often close to a multiple of an earlier signal's: the
// encoder picks one of the signals before it in its block (so that a block
// still decodes on its own) and a weight k in units of 2^-kPredictionShift,
// and codes r = y - floor((k x + 2^(shift-1)) / 2^shift). The prediction is
// lossless (integers in, integers out): it changes the bytes, never the
// decoded coefficients.
inline constexpr int kPredictionShift = 5;
inline constexpr int kMaxPredictionWeight = 1024;  // |k| <= 32 (in units of 2^-5)

struct SegmentPrediction {
  int distance = 0;  // 0: not predicted, else the reference is the signal `distance` before this one
  int weight = 0;    // k, nonzero when predicted
};

// The series a segment is coded as: the approximation (s = 0) as differences
// of consecutive values (the first from 0), details as they are.
inline std::int64_t SeriesValue(const std::int32_t* q, const int* begin, int s, int i) {
  return s == 0 && i > begin[0] ? static_cast<std::int64_t>(q[i]) - q[i - 1] : q[i];
}

// The prediction of value i of segment s from reference signal `reference`.
// The approximation's first value is not predicted (its series value is the
// level itself, not a difference).
inline std::int64_t PredictedValue(const std::int32_t* reference, const int* begin, int s, int i, int weight) {
  if (s == 0 && i == begin[0]) return 0;
  const std::int64_t x = SeriesValue(reference, begin, s, i);
  return (weight * x + (std::int64_t{1} << (kPredictionShift - 1))) >> kPredictionShift;  // floor: arithmetic shift
}

// Neighbourhood class of a value: the bit length of the mean magnitude of
// the (up to) three values before it in the segment, at most kClasses - 1.
// A local scale, so the models follow a signal's loud and quiet stretches.
struct CoefficientModels {
  static constexpr int kClasses = 9;
  rc::AdaptiveBit zero[wclip::kMaxSegments][kClasses];
  rc::AdaptiveBit sign[wclip::kMaxSegments][3];
  rc::AdaptiveBit length[wclip::kMaxSegments][kClasses][kMagnitudeLengths];
  rc::AdaptiveBit mantissa[wclip::kMaxSegments][kMagnitudeLengths];
  rc::AdaptiveBit predicted[wclip::kMaxSegments];
  IntegerModels distance, weight;
};

// Codes (or decodes into) q[begin[s] .. begin[s + 1]) for s in [0, segments),
// each segment preceded by its prediction (prediction[s]: input to an
// encoder, output of a decoder). `available` is how many signals before this
// one can be referenced (those of its block); reference(d) returns the values
// of the signal d before this one, 1 <= d <= available.
// Values are limited to |v| < 2^30 (residuals of approximation differences
// too); a decoder that meets a longer length, an impossible prediction or a
// value beyond 32 bits stops and returns false.
template <typename Coder, typename Reference>
bool CodeCoefficients(Coder& coder, CoefficientModels& m, std::int32_t* q, const int* begin, int segments, SegmentPrediction* prediction,
                      int available, Reference reference) {
  for (int s = 0; s < segments; ++s) {
    SegmentPrediction& p = prediction[s];
    const std::int32_t* ref = nullptr;
    // With no signal before it in its block a segment is not predicted and
    // the flag is not coded.
    if (available > 0 && coder.Bit(m.predicted[s], p.distance != 0)) {
      std::int64_t distance, weight;
      if (!CodeSigned(coder, m.distance, p.distance - 1, &distance) || !CodeSigned(coder, m.weight, p.weight, &weight)) return false;
      if (distance < 0 || distance >= available || weight == 0 || weight < -kMaxPredictionWeight || weight > kMaxPredictionWeight) return false;
      p.distance = static_cast<int>(distance) + 1, p.weight = static_cast<int>(weight);
      ref = reference(p.distance);
    } else {
      p = {};
    }
    std::uint32_t recent[3] = {0, 0, 0};  // magnitudes of the last three values, for the class
    int previous_sign = 0;
    int seen = 0;
    for (int i = begin[s]; i < begin[s + 1]; ++i) {
      const std::int64_t predicted = ref ? PredictedValue(ref, begin, s, i, p.weight) : 0;
      const std::int64_t actual = SeriesValue(q, begin, s, i) - predicted;
      // An encoder's residual beyond the coder's 2^30 makes CodeMagnitude fail.
      const std::uint64_t absolute = static_cast<std::uint64_t>(actual < 0 ? -actual : actual);
      const std::uint32_t magnitude_in = static_cast<std::uint32_t>(std::min<std::uint64_t>(absolute, std::uint64_t{1} << 30));
      const int count = seen < 3 ? seen : 3;
      const std::uint32_t sum = recent[0] + recent[1] + recent[2];  // |v| < 2^30 each: no overflow
      const std::uint32_t mean = count == 3 ? sum / 3 : count == 2 ? sum / 2 : sum;  // constant divisors: no division instruction
      const int width = static_cast<int>(std::bit_width(mean));
      const int cls = width < CoefficientModels::kClasses - 1 ? width : CoefficientModels::kClasses - 1;
      std::uint32_t magnitude = 0;
      int negative = 0;
      if (coder.Bit(m.zero[s][cls], magnitude_in != 0)) {
        negative = coder.Bit(m.sign[s][previous_sign], actual < 0);
        if (!CodeMagnitude(coder, m.length[s][cls], m.mantissa[s], magnitude_in, &magnitude)) return false;
      }
      recent[seen % 3] = magnitude;
      previous_sign = magnitude == 0 ? 0 : 1 + negative;
      ++seen;
      const std::int64_t series = predicted + (negative ? -static_cast<std::int64_t>(magnitude) : magnitude);
      const std::int64_t value = s == 0 && i > begin[0] ? q[i - 1] + series : series;
      if (value < INT32_MIN || value > INT32_MAX) return false;
      q[i] = static_cast<std::int32_t>(value);
    }
  }
  return true;
}

}  // namespace wavanim

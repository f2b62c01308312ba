#include "wavanim/bake/codec/coefficient_prediction.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace wavanim {

namespace {

// Bits of the residual series of segment s of y predicted from x with weight
// k (k = 0: y alone), or -1 when a residual would leave the coder's range.
std::int64_t ResidualBits(const std::int32_t* y, const std::int32_t* x, const int* begin, int s, int k) {
  std::int64_t bits = 0;
  for (int i = begin[s]; i < begin[s + 1]; ++i) {
    const std::int64_t r = SeriesValue(y, begin, s, i) - (k ? PredictedValue(x, begin, s, i, k) : 0);
    const std::uint64_t magnitude = static_cast<std::uint64_t>(r < 0 ? -r : r);
    if (magnitude >= (std::uint64_t{1} << 30)) return -1;
    bits += std::bit_width(magnitude);
  }
  return bits;
}

}  // namespace

void ChoosePredictions(const std::vector<const std::int32_t*>& signals, int a, int available, const int* begin, int segments,
                       SegmentPrediction* out) {
  const std::int32_t* y = signals[a];
  for (int s = 0; s < segments; ++s) {
    out[s] = {};
    const std::int64_t plain = ResidualBits(y, nullptr, begin, s, 0);
    std::int64_t best = plain;
    // The approximation's first value is not predicted (PredictedValue).
    const int first = s == 0 ? begin[0] + 1 : begin[s];
    for (int d = 1; d <= std::min(a, available); ++d) {
      const std::int32_t* x = signals[a - d];
      double xx = 0, xy = 0;
      for (int i = first; i < begin[s + 1]; ++i) {
        const double xi = static_cast<double>(SeriesValue(x, begin, s, i));
        xx += xi * xi, xy += xi * static_cast<double>(SeriesValue(y, begin, s, i));
      }
      if (xx == 0) continue;
      const double k = std::round(xy / xx * (1 << kPredictionShift));
      if (k == 0 || std::abs(k) > kMaxPredictionWeight) continue;
      const std::int64_t bits = ResidualBits(y, x, begin, s, static_cast<int>(k));
      if (bits >= 0 && bits < best) best = bits, out[s] = {d, static_cast<int>(k)};
    }
    // The least-squares weight minimises the squared residual, not its bits:
    // try the weights around it.
    if (out[s].distance) {
      const int fitted = out[s].weight;
      for (int k = fitted - 3; k <= fitted + 3; ++k) {
        if (k == 0 || k == fitted || std::abs(k) > kMaxPredictionWeight) continue;
        const std::int64_t bits = ResidualBits(y, signals[a - out[s].distance], begin, s, k);
        if (bits >= 0 && bits < best) best = bits, out[s].weight = k;
      }
    }
    if (100 * best > 97 * plain) out[s] = {};
  }
}

}  // namespace wavanim

#include "wavanim/bake/codec/coefficient_prediction.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace wavanim {

namespace {

constexpr int kMaxDistance = wclip::kBlockSignals - 1;

// Bits of the residual series of segment s of y predicted from x with weight
// k (x = nullptr: y alone), or -1 when a residual would leave the coder's range.
std::int64_t ResidualBits(const std::int32_t* y, const std::int32_t* x, const int* begin, int s, int k) {
  std::int64_t bits = 0;
  for (int i = begin[s]; i < begin[s + 1]; ++i) {
    const std::int64_t r = SeriesValue(y, begin, s, i) - (x ? PredictedValue(x, begin, s, i, k) : 0);
    const std::uint64_t magnitude = static_cast<std::uint64_t>(r < 0 ? -r : r);
    if (magnitude >= (std::uint64_t{1} << 30)) return -1;
    bits += std::bit_width(magnitude);
  }
  return bits;
}

}  // namespace

void PredictionChooser::Update(const std::vector<const std::int32_t*>& signals, int n, const int* begin, int segments) {
  const bool same_layout = n == n_ && segments == segments_ && signals.size() == signals_.size() &&
                           std::equal(begin, begin + segments + 1, begin_);
  if (!same_layout) {
    signals_.assign(signals.size(), Signal{});
    n_ = n, segments_ = segments;
    std::copy(begin, begin + segments + 1, begin_);
  }
  for (std::size_t a = 0; a < signals.size(); ++a) {
    Signal& g = signals_[a];
    if (g.version != 0 && std::memcmp(g.q.data(), signals[a], sizeof(std::int32_t) * n) == 0) continue;
    g.version = next_version_++;
    g.q.assign(signals[a], signals[a] + n);
    for (int s = 0; s < segments; ++s) {
      // The approximation's first value is not predicted (PredictedValue).
      double norm = 0;
      for (int i = s == 0 ? begin[0] + 1 : begin[s]; i < begin[s + 1]; ++i) {
        const double x = static_cast<double>(SeriesValue(g.q.data(), begin, s, i));
        norm += x * x;
      }
      g.norm[s] = norm;
      g.plain[s] = ResidualBits(g.q.data(), nullptr, begin, s, 0);
    }
    g.pairs.assign(static_cast<std::size_t>(kMaxDistance) * segments, Pair{});  // all measured on the old q
    g.choice_valid = false;
  }
}

std::int64_t PredictionChooser::Bits(int a, int reference, int s, int weight) const {
  return ResidualBits(signals_[a].q.data(), signals_[reference].q.data(), begin_, s, weight);
}

PredictionChooser::Pair PredictionChooser::Measure(int a, int reference, int s) const {
  const std::int32_t *y = signals_[a].q.data(), *x = signals_[reference].q.data();
  const double xx = signals_[reference].norm[s];
  if (xx == 0) return {};
  double xy = 0;
  for (int i = s == 0 ? begin_[0] + 1 : begin_[s]; i < begin_[s + 1]; ++i)
    xy += static_cast<double>(SeriesValue(x, begin_, s, i)) * static_cast<double>(SeriesValue(y, begin_, s, i));
  const double k = std::round(xy / xx * (1 << kPredictionShift));
  if (k == 0 || std::abs(k) > kMaxPredictionWeight) return {};
  return {Bits(a, reference, s, static_cast<int>(k)), static_cast<int>(k)};
}

void PredictionChooser::Choose(int a, int first, SegmentPrediction* out) {
  Signal& g = signals_[a];
  bool row_changed = !g.choice_valid || g.choice_first != first;
  for (int d = 1; d <= a - first; ++d) {
    const int reference = a - d;
    for (int s = 0; s < segments_; ++s) {
      Pair& pair = g.pairs[static_cast<std::size_t>(d - 1) * segments_ + s];
      if (pair.reference_version == signals_[reference].version) continue;
      pair = Measure(a, reference, s);
      pair.reference_version = signals_[reference].version;
      row_changed = true;
    }
  }
  if (row_changed) {
    for (int s = 0; s < segments_; ++s) {
      SegmentPrediction& c = g.choice[s];
      c = {};
      const std::int64_t plain = g.plain[s];
      std::int64_t best = plain;
      for (int d = 1; d <= a - first; ++d) {
        const Pair& p = g.pairs[static_cast<std::size_t>(d - 1) * segments_ + s];
        if (p.bits >= 0 && p.bits < best) best = p.bits, c = {d, p.weight};
      }
      // The least-squares weight minimises the squared residual, not its
      // bits: try the weights around it.
      if (c.distance) {
        const int fitted = c.weight;
        for (int k = fitted - 3; k <= fitted + 3; ++k) {
          if (k == 0 || k == fitted || std::abs(k) > kMaxPredictionWeight) continue;
          const std::int64_t bits = Bits(a, a - c.distance, s, k);
          if (bits >= 0 && bits < best) best = bits, c.weight = k;
        }
      }
      if (plain < 0 || 100 * best > 97 * plain) c = {};
    }
    g.choice_valid = true;
    g.choice_first = first;
  }
  std::copy(g.choice, g.choice + segments_, out);
}

void ChoosePredictions(const std::vector<const std::int32_t*>& signals, int a, int first, const int* begin, int segments,
                       SegmentPrediction* out) {
  // Only signals [first, a] are read: a chooser over that range.
  std::vector<const std::int32_t*> range(signals.begin() + first, signals.begin() + a + 1);
  PredictionChooser chooser;
  chooser.Update(range, begin[segments], begin, segments);
  chooser.Choose(a - first, 0, out);
}

}  // namespace wavanim

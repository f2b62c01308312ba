#include "wavanim/bake/codec/closed_loop_rounding.h"

#include <algorithm>
#include <cmath>

#include "wavanim/runtime/wavelet.h"
#include "wavanim/runtime/coefficient_planes.h"

namespace wavanim {

namespace {

// Impulses this many coefficients apart in one segment have disjoint basis
// functions (a level-l function spans fewer than 12 * 2^l samples; the test
// checks every coefficient against a single-impulse inverse), so one inverse
// transform yields the functions of all of them.
constexpr int kImpulseStride = 64;

}  // namespace

SynthesisBasis::SynthesisBasis(int n, int levels) : n_(n), levels_(levels) {
  int begin[wclip::kMaxSegments + 1];
  wclip::SegmentBegins(n, levels, begin);
  std::vector<std::vector<Entry>> of(static_cast<std::size_t>(n));
  std::vector<double> x(n), scratch(n);
  for (int s = 0; s <= levels; ++s) {
    const int length = begin[s + 1] - begin[s];
    // Level of the segment and where its coefficient i sits, in samples.
    const int level = s == 0 ? levels : levels - s + 1;
    auto centre = [&](int i) { return s == 0 ? i << level : (2 * i + 1) << (level - 1); };
    const int reach = (kImpulseStride / 2) << level;
    for (int phase = 0; phase < std::min(kImpulseStride, length); ++phase) {
      std::fill(x.begin(), x.end(), 0.0);
      for (int i = phase; i < length; i += kImpulseStride) x[begin[s] + i] = 1.0;
      wavelet::Inverse<double>(x, scratch, levels);
      for (int i = phase; i < length; i += kImpulseStride)
        for (int f = std::max(0, centre(i) - reach); f < std::min(n, centre(i) + reach); ++f)
          if (x[f] != 0.0) of[begin[s] + i].push_back({f, x[f]});
    }
  }
  offset_.reserve(n + 1);
  offset_.push_back(0);
  for (const std::vector<Entry>& e : of) {
    entries_.insert(entries_.end(), e.begin(), e.end());
    offset_.push_back(static_cast<int>(entries_.size()));
  }
}

double RefineRounding(const SynthesisBasis& basis, std::span<const double> samples, const double* segment_step, std::span<std::int32_t> q,
                      int max_sweeps) {
  const int n = basis.frame_count();
  int begin[wclip::kMaxSegments + 1];
  wclip::SegmentBegins(n, basis.levels(), begin);
  std::vector<double> step(n), residual(n), scratch(n);
  for (int s = 0; s <= basis.levels(); ++s) std::fill(step.begin() + begin[s], step.begin() + begin[s + 1], segment_step[s]);
  // residual = synthesis(q * step) - samples
  for (int k = 0; k < n; ++k) residual[k] = q[k] * step[k];
  wavelet::Inverse<double>(residual, scratch, basis.levels());
  for (int f = 0; f < n; ++f) residual[f] -= samples[f];
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int moves = 0;
    for (int k = 0; k < n; ++k) {
      // The error is quadratic in q_k: sum (r + m step phi)^2 is least at
      // m = -<phi, r> / (step |phi|^2); the nearest integer is the best move.
      double dot = 0, norm = 0;
      for (const SynthesisBasis::Entry& e : basis.Of(k)) dot += e.weight * residual[e.frame], norm += e.weight * e.weight;
      if (norm == 0) continue;
      const double m = std::round(-dot / (step[k] * norm));
      if (m == 0 || std::abs(q[k] + m) > 1.0e9) continue;
      q[k] += static_cast<std::int32_t>(m);
      for (const SynthesisBasis::Entry& e : basis.Of(k)) residual[e.frame] += m * step[k] * e.weight;
      ++moves;
    }
    if (moves == 0) break;
  }
  double error = 0;
  for (const double r : residual) error += r * r;
  return error;
}

}  // namespace wavanim

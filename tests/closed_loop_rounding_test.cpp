// Closed-loop rounding (bake/include/wavanim/bake/codec/closed_loop_rounding.h):
// the basis functions are the inverse transform's, and the rounding lowers
// the reconstruction error of the nearest rounding it starts from.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "wavanim/bake/codec/closed_loop_rounding.h"
#include "wavanim/runtime/coefficient_planes.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {
namespace {

// Every coefficient's basis function, for lengths around every boundary case
// and every level count, equals the inverse transform of its unit impulse.
TEST(ClosedLoopRounding, BasisFunctionsAreTheInverseOfUnitImpulses) {
  for (int n = 1; n <= 300; n += (n < 40 ? 1 : 37)) {
    for (int levels = 0; levels <= std::min(wavelet::LevelCount(n), wclip::kMaxSegments - 1); ++levels) {
      const SynthesisBasis basis(n, levels);
      std::vector<double> x(n), scratch(n);
      for (int k = 0; k < n; ++k) {
        std::fill(x.begin(), x.end(), 0.0);
        x[k] = 1.0;
        wavelet::Inverse<double>(x, scratch, levels);
        std::vector<double> from_basis(n, 0.0);
        for (const SynthesisBasis::Entry& e : basis.Of(k)) from_basis[e.frame] = e.weight;
        ASSERT_EQ(from_basis, x) << "n " << n << " levels " << levels << " coefficient " << k;
      }
    }
  }
}

double SquaredError(const std::vector<std::int32_t>& q, const double* segment_step, int levels, const std::vector<double>& samples) {
  const int n = static_cast<int>(samples.size());
  int begin[wclip::kMaxSegments + 1];
  wclip::SegmentBegins(n, levels, begin);
  std::vector<double> x(n), scratch(n);
  for (int s = 0; s <= levels; ++s)
    for (int k = begin[s]; k < begin[s + 1]; ++k) x[k] = q[k] * segment_step[s];
  wavelet::Inverse<double>(x, scratch, levels);
  double e = 0;
  for (int f = 0; f < n; ++f) e += (x[f] - samples[f]) * (x[f] - samples[f]);
  return e;
}

// On random smooth signals the refined integers reconstruct with a smaller
// squared error than the nearest rounding (by 8 % at one level, 17 % at three),
// the returned error is that of the integers, and with no transform (levels
// = 0, where the nearest rounding is optimal) nothing moves.
TEST(ClosedLoopRounding, LowersTheErrorOfTheNearestRounding) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const int levels : {0, 1, 2, 3}) {
    double nearest_total = 0, refined_total = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const int n = 100 + 37 * trial;
      std::vector<double> samples(n), c;
      double v = 0;
      for (double& x : samples) x = (v += 0.05 * noise(rng)) + 0.002 * noise(rng);
      c = samples;
      std::vector<double> scratch(n);
      wavelet::Forward<double>(c, scratch, levels);
      int begin[wclip::kMaxSegments + 1];
      wclip::SegmentBegins(n, levels, begin);
      double step[wclip::kMaxSegments];
      std::vector<std::int32_t> q(n);
      for (int s = 0; s <= levels; ++s) {
        step[s] = 0.01 * (s == 0 ? 1.0 : 1.3);
        for (int k = begin[s]; k < begin[s + 1]; ++k) q[k] = static_cast<std::int32_t>(std::lround(c[k] / step[s]));
      }
      const std::vector<std::int32_t> nearest = q;
      const double before = SquaredError(q, step, levels, samples);
      const double after = RefineRounding(SynthesisBasis(n, levels), samples, step, q);
      EXPECT_NEAR(after, SquaredError(q, step, levels, samples), 1e-9 * before);
      EXPECT_LE(after, before * (1 + 1e-12));
      if (levels == 0) {
        EXPECT_EQ(q, nearest);
      }
      nearest_total += before, refined_total += after;
    }
    if (levels > 0) {
      EXPECT_LT(refined_total, 0.95 * nearest_total) << levels << " levels";  // measured 0.92, 0.86, 0.83
    }
  }
}

}  // namespace
}  // namespace wavanim

// The lifting transform: perfect reconstruction at every length, exact
// reproduction of cubics, and the predict stencils' polynomial exactness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "wavanim/runtime/wavelet.h"
#include "wavanim/runtime/wavelet_synthesis.h"

namespace wavanim {
namespace {

TEST(Wavelet, LevelCounts) {
  EXPECT_EQ(wavelet::LevelCount(1), 0);
  EXPECT_EQ(wavelet::LevelCount(2), 1);
  EXPECT_EQ(wavelet::LevelCount(3), 2);
  EXPECT_EQ(wavelet::LevelCount(4), 2);
  EXPECT_EQ(wavelet::LevelCount(5), 3);
  EXPECT_EQ(wavelet::LevelCount(2751), 12);
  EXPECT_EQ(wavelet::ApproximationLength(2751, 12), 1);
}

TEST(Wavelet, PerfectReconstructionForEveryLength1To300) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int n = 1; n <= 300; ++n) {
    std::vector<float> x(n), y, scratch(n);
    double scale = 0;
    for (int i = 0; i < n; ++i) {
      x[i] = static_cast<float>(std::sin(0.05 * i) * 3 + noise(rng));
      scale = std::max(scale, std::abs(double(x[i])));
    }
    y = x;
    wavelet::Forward<float>(y, scratch);
    wavelet::Inverse<float>(y, scratch);
    for (int i = 0; i < n; ++i) ASSERT_NEAR(y[i], x[i], 1e-6 * scale * 4) << "n=" << n << " i=" << i;
    std::vector<double> xd(x.begin(), x.end()), yd = xd, sd(n);
    wavelet::Forward<double>(yd, sd);
    wavelet::Inverse<double>(yd, sd);
    for (int i = 0; i < n; ++i) ASSERT_NEAR(yd[i], xd[i], 1e-12 * scale) << "n=" << n;
  }
}

TEST(Wavelet, CubicsHaveNoDetailCoefficientsAtTheFinestLevel) {
  // The predict step is exact for polynomials up to degree 3, boundaries
  // included: every finest-level detail of a cubic is zero.
  for (const int n : {8, 9, 16, 31, 100, 257}) {
    std::vector<double> x(n), scratch(n);
    for (int i = 0; i < n; ++i) {
      const double t = i / 10.0;
      x[i] = 1.0 - 2.0 * t + 0.5 * t * t - 0.1 * t * t * t;
    }
    // One level by hand: the finest details are the odd samples minus the prediction.
    const int evens = (n + 1) / 2, odds = n / 2;
    for (int i = 0; i < odds; ++i) {
      int index[4];
      double weight[4];
      const int count = wavelet::PredictStencil(i, evens, index, weight);
      double p = 0;
      for (int k = 0; k < count; ++k) p += weight[k] * x[2 * index[k]];
      EXPECT_NEAR(x[2 * i + 1] - p, 0.0, 1e-12) << "n=" << n << " i=" << i;
    }
    // And the transform's finest-level details (the last floor(n/2) coefficients) vanish.
    wavelet::Forward<double>(x, scratch);
    for (int i = n - odds; i < n; ++i) EXPECT_NEAR(x[i], 0.0, 1e-11) << "n=" << n;
  }
}

TEST(Wavelet, InteriorStencilIsTheFourPointDeslauriersDubuc) {
  int index[4];
  double weight[4];
  ASSERT_EQ(wavelet::PredictStencil(5, 20, index, weight), 4);
  EXPECT_EQ(index[0], 4);
  EXPECT_DOUBLE_EQ(weight[0], -1.0 / 16);
  EXPECT_DOUBLE_EQ(weight[1], 9.0 / 16);
  EXPECT_DOUBLE_EQ(weight[2], 9.0 / 16);
  EXPECT_DOUBLE_EQ(weight[3], -1.0 / 16);
  // Left boundary: the one-sided cubic (5, 15, -5, 1)/16.
  ASSERT_EQ(wavelet::PredictStencil(0, 20, index, weight), 4);
  EXPECT_DOUBLE_EQ(weight[0], 5.0 / 16);
  EXPECT_DOUBLE_EQ(weight[1], 15.0 / 16);
  EXPECT_DOUBLE_EQ(weight[2], -5.0 / 16);
  EXPECT_DOUBLE_EQ(weight[3], 1.0 / 16);
}

TEST(Wavelet, ConstantSignalHasOneNonZeroCoefficient) {
  for (const int n : {1, 2, 7, 64, 100}) {
    std::vector<float> x(n, 2.5f), scratch(n);
    wavelet::Forward<float>(x, scratch);
    EXPECT_NEAR(x[0], 2.5f, 1e-5f);
    for (int i = 1; i < n; ++i) EXPECT_NEAR(x[i], 0.0f, 1e-5f) << n;
  }
}

}  // namespace
}  // namespace wavanim

namespace wavanim {
namespace {

TEST(Wavelet, PartialLevelsReconstructAndLeaveTheApproximationFirst) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const int n : {1, 2, 7, 33, 100, 257}) {
    for (int levels = 0; levels <= wavelet::LevelCount(n); ++levels) {
      std::vector<double> x(n), scratch(n);
      for (double& v : x) v = noise(rng);
      // A constant offset lands only in the approximation (the update keeps the mean).
      std::vector<double> y = x, c(n, 7.0);
      wavelet::Forward<double>(y, scratch, levels);
      wavelet::Forward<double>(c, scratch, levels);
      for (int i = wavelet::ApproximationLength(n, levels); i < n; ++i) ASSERT_NEAR(c[i], 0.0, 1e-12);
      wavelet::Inverse<double>(y, scratch, levels);
      for (int i = 0; i < n; ++i) ASSERT_NEAR(y[i], x[i], 1e-12) << "n=" << n << " levels=" << levels;
    }
  }
}

TEST(WaveletSynthesis, RowTimesCoefficientsIsTheInverseTransformAtEverySample) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1.0);
  int widest = 0;
  for (int n = 1; n <= 700; n += (n < 80 ? 1 : 37)) {
    for (int levels = 0; levels <= std::min(wavelet::LevelCount(n), wavelet::kMaxLevels); ++levels) {
      std::vector<double> c(n), x, scratch(n);
      for (double& v : c) v = noise(rng);
      x = c;
      wavelet::Inverse<double>(x, scratch, levels);
      const int approximation = wavelet::ApproximationLength(n, levels);
      for (int t = 0; t < n; ++t) {
        wavelet::SynthesisRow row;
        wavelet::SynthesisWeights(n, levels, t, &row);
        widest = std::max(widest, row.count);
        ASSERT_EQ(row.segment_end[levels], row.count);
        double sum = 0;
        for (int k = 0; k < row.count; ++k) {
          ASSERT_LT(row.index[k], static_cast<unsigned>(n));
          if (k > 0) { ASSERT_LT(row.index[k - 1], row.index[k]); }
          sum += row.weight[k] * c[row.index[k]];
        }
        // Segment 0 is the approximation, segment s the details d_{L-s+1}.
        for (int k = 0; k < row.segment_end[0]; ++k) ASSERT_LT(row.index[k], static_cast<unsigned>(approximation));
        for (int s = 1; s <= levels; ++s) {
          const unsigned begin = wavelet::ApproximationLength(n, levels - s + 1), end = wavelet::ApproximationLength(n, levels - s);
          for (int k = row.segment_end[s - 1]; k < row.segment_end[s]; ++k) {
            ASSERT_GE(row.index[k], begin);
            ASSERT_LT(row.index[k], end);
          }
        }
        ASSERT_NEAR(sum, x[t], 1e-5 * (1 + std::abs(x[t]))) << "n=" << n << " levels=" << levels << " t=" << t;
      }
    }
  }
  EXPECT_LE(widest, wavelet::kMaxSynthesisTerms);
  RecordProperty("widest_row", widest);
}

}  // namespace
}  // namespace wavanim

namespace wavanim {
namespace {

// Every length below 200 (all residues of the period up to 2^7, so the end
// margins are checked for every level count) and a few long ones.
std::vector<int> FastRowLengths() {
  std::vector<int> n;
  for (int i = 1; i < 200; ++i) n.push_back(i);
  for (const int i : {333, 500, 1001, 2048}) n.push_back(i);
  return n;
}

TEST(WaveletSynthesis, FastRowsEqualTheTransposedLiftingForEveryTime) {
  for (const int n : FastRowLengths()) {
    for (int levels = 0; levels <= std::min(wavelet::LevelCount(n), wavelet::kMaxTableLevels); ++levels) {
      for (int t = 0; t < n; ++t) {
        wavelet::SynthesisRow a, b;
        wavelet::SynthesisWeights(n, levels, t, &a);
        wavelet::SynthesisWeightsFast(n, levels, t, &b);
        ASSERT_EQ(a.count, b.count) << "n=" << n << " L=" << levels << " t=" << t;
        for (int s = 0; s <= levels; ++s) ASSERT_EQ(a.segment_end[s], b.segment_end[s]);
        for (int k = 0; k < a.count; ++k) {
          ASSERT_EQ(a.index[k], b.index[k]) << "n=" << n << " L=" << levels << " t=" << t;
          ASSERT_NEAR(a.weight[k], b.weight[k], 1e-6f);
        }
      }
    }
  }
}

TEST(WaveletSynthesis, FastPairRowsEqualTheMergedRowsOfBothFramesForEveryTime) {
  for (const int n : FastRowLengths()) {
    for (int levels = 0; levels <= std::min(wavelet::LevelCount(n), wavelet::kMaxTableLevels); ++levels) {
      for (int t = 0; t < n; ++t) {
        wavelet::SynthesisRow r0, r1;
        wavelet::SynthesisWeights(n, levels, t, &r0);
        wavelet::SynthesisWeights(n, levels, std::min(t + 1, n - 1), &r1);
        auto a = std::make_unique<wavelet::SynthesisPairRow>(), b = std::make_unique<wavelet::SynthesisPairRow>();
        wavelet::MergeSynthesisRows(r0, &r1, levels + 1, a.get());
        wavelet::SynthesisPairWeightsFast(n, levels, t, b.get());
        ASSERT_EQ(a->count, b->count) << "n=" << n << " L=" << levels << " t=" << t;
        for (int s = 0; s <= levels; ++s) ASSERT_EQ(a->segment_end[s], b->segment_end[s]);
        for (int k = 0; k < a->count; ++k) {
          ASSERT_EQ(a->index[k], b->index[k]) << "n=" << n << " L=" << levels << " t=" << t;
          ASSERT_NEAR(a->weight[0][k], b->weight[0][k], 1e-6f);
          ASSERT_NEAR(a->weight[1][k], b->weight[1][k], 1e-6f);
        }
        // The merge keeps every coefficient once, in index order, and each row's weights.
        for (int k = 1; k < a->count; ++k) ASSERT_LT(a->index[k - 1], a->index[k]);
        float w0 = 0.0f, m0 = 0.0f;
        for (int k = 0; k < r0.count; ++k) w0 += r0.weight[k];
        for (int k = 0; k < a->count; ++k) m0 += a->weight[0][k];
        ASSERT_NEAR(w0, m0, 1e-5f);
      }
    }
  }
}

}  // namespace
}  // namespace wavanim

#include "wavanim/bake/codec/pca_baseline.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "wavanim/bake/codec/clip_signals.h"
#include "wavanim/pose_prior/symmetric_eigen.h"

namespace wavanim {

namespace {

bool IsRootTranslation(const Skeleton& s, const ClipSignal& x) {
  return s.joints[x.joint].parent < 0 && x.kind <= wclip::SignalKind::kTranslationZ;
}

// 16-bit quantisation of a series with its own range: the decoded values.
std::vector<double> Quantise16(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double range = *hi - *lo;
  std::vector<double> out(v.size(), *lo);
  if (range <= 0) return out;
  const double step = range / 65535.0;
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = *lo + std::round((v[i] - *lo) / step) * step;
  return out;
}

}  // namespace

PcaResult PcaCompress(const Clip& clip, int components, const ErrorMetricsOptions& metrics) {
  const Skeleton& skeleton = *clip.skeleton;
  ClipSignals signals = ExtractSignals(clip);
  const int n = clip.frame_count;
  std::vector<int> pose_signals, root;
  for (int i = 0; i < static_cast<int>(signals.signals.size()); ++i)
    (IsRootTranslation(skeleton, signals.signals[i]) ? root : pose_signals).push_back(i);
  const int m = static_cast<int>(pose_signals.size());
  const int p = std::clamp(components, 0, m);
  Eigen::MatrixXd x(m, n);
  for (int r = 0; r < m; ++r)
    for (int f = 0; f < n; ++f) x(r, f) = signals.signals[pose_signals[r]].values[f];
  const Eigen::VectorXd mean = x.rowwise().mean();
  x.colwise() -= mean;
  Eigen::MatrixXd basis(m, p);
  if (p > 0) {
    const Eigen::MatrixXd covariance = x * x.transpose() / std::max(1, n - 1);
    basis = DecomposeSymmetric(covariance).vectors.leftCols(p);
  }
  // The reconstruction matrix and mean are stored as f32.
  const Eigen::MatrixXd basis32 = basis.cast<float>().cast<double>();
  const Eigen::VectorXd mean32 = mean.cast<float>().cast<double>();
  Eigen::MatrixXd y = basis32.transpose() * x;  // p x n
  for (int k = 0; k < p; ++k) {
    std::vector<double> row(n);
    for (int f = 0; f < n; ++f) row[f] = y(k, f);
    row = Quantise16(row);
    for (int f = 0; f < n; ++f) y(k, f) = row[f];
  }
  const Eigen::MatrixXd reconstructed = (basis32 * y).colwise() + mean32;
  for (int r = 0; r < m; ++r)
    for (int f = 0; f < n; ++f) signals.signals[pose_signals[r]].values[f] = reconstructed(r, f);
  for (const int i : root) signals.signals[i].values = Quantise16(signals.signals[i].values);

  PcaResult out;
  out.components = p;
  out.decoded.skeleton = clip.skeleton;
  out.decoded.sample_rate = clip.sample_rate;
  out.decoded.Allocate(n);
  SignalsToClip(signals, &out.decoded);
  out.error = MeasureError(clip, out.decoded, metrics);
  out.bytes = 16 + 4 * static_cast<std::size_t>(m + m * p) + 8 * static_cast<std::size_t>(p + 3) + 2 * static_cast<std::size_t>(n) * (p + 3);
  return out;
}

}  // namespace wavanim

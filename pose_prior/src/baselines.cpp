#include "wavanim/pose_prior/baselines.h"

#include <cmath>
#include <numbers>

#include "wavanim/base/error.h"
#include "wavanim/pose_prior/symmetric_eigen.h"

namespace wavanim {

GaussianPrior::GaussianPrior(Eigen::VectorXd mean, Eigen::MatrixXd covariance)
    : mean_(std::move(mean)), covariance_(std::move(covariance)) {
  if (covariance_.rows() != mean_.size() || covariance_.cols() != mean_.size() || !covariance_.allFinite() || !mean_.allFinite())
    throw Error("Gaussian prior: inconsistent or non-finite parameters");
  llt_.compute(covariance_);
  if (llt_.info() != Eigen::Success) throw Error("Gaussian prior: covariance is not positive definite");
  log_det_ = 2.0 * llt_.matrixLLT().diagonal().array().log().sum();
}

GaussianPrior GaussianPrior::Fit(const Eigen::MatrixXd& poses, const Eigen::VectorXd& floor) {
  if (poses.cols() < 2) throw Error("Gaussian prior: need at least two poses");
  const Eigen::VectorXd mean = poses.rowwise().mean();
  const Eigen::MatrixXd centred = poses.colwise() - mean;
  Eigen::MatrixXd cov = centred * centred.transpose() / static_cast<double>(poses.cols());
  cov.diagonal() += floor;
  return GaussianPrior(mean, cov);
}

GaussianPrior GaussianPrior::Fit(const Eigen::MatrixXd& poses, const MeasuredDofs& measured, const Eigen::VectorXd& floor) {
  if (measured.complete()) return Fit(poses, floor);
  if (poses.cols() < 2) throw Error("Gaussian prior: need at least two poses");
  const int r = static_cast<int>(poses.rows());
  const std::vector<PatternGroup> groups = GroupByPattern(measured, r, poses.cols());
  const double n = static_cast<double>(poses.cols());
  // Start: every DOF's measured mean and variance, no correlation.
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(r), count = Eigen::VectorXd::Zero(r), sum2 = Eigen::VectorXd::Zero(r);
  for (const PatternGroup& g : groups)
    for (const Eigen::Index j : g.poses)
      for (const int i : g.measured) mean[i] += poses(i, j), sum2[i] += poses(i, j) * poses(i, j), count[i] += 1.0;
  mean = mean.cwiseQuotient(count.cwiseMax(1.0));
  Eigen::MatrixXd cov = (sum2.cwiseQuotient(count.cwiseMax(1.0)) - mean.cwiseAbs2()).cwiseMax(0.0).asDiagonal();
  cov.diagonal() += floor;
  // EM: the unmeasured values by their conditional mean, the scatter with
  // their conditional covariance; the measured DOFs' likelihood rises.
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(r);
    Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(r, r);
    for (const PatternGroup& g : groups) {
      const Eigen::Index o = static_cast<Eigen::Index>(g.measured.size()), m = static_cast<Eigen::Index>(g.unmeasured.size());
      Eigen::MatrixXd B(m, o), conditional(m, m);
      if (m > 0) {
        Eigen::MatrixXd c_oo(o, o), c_mo(m, o), c_mm(m, m);
        for (Eigen::Index a = 0; a < o; ++a)
          for (Eigen::Index b = 0; b < o; ++b) c_oo(a, b) = cov(g.measured[a], g.measured[b]);
        for (Eigen::Index a = 0; a < m; ++a) {
          for (Eigen::Index b = 0; b < o; ++b) c_mo(a, b) = cov(g.unmeasured[a], g.measured[b]);
          for (Eigen::Index b = 0; b < m; ++b) c_mm(a, b) = cov(g.unmeasured[a], g.unmeasured[b]);
        }
        const Eigen::LLT<Eigen::MatrixXd> llt(c_oo);
        B = llt.solve(c_mo.transpose()).transpose();
        conditional = c_mm - B * c_mo.transpose();
      }
      Eigen::VectorXd x(r), xo(o);
      for (const Eigen::Index j : g.poses) {
        x = poses.col(j);
        for (Eigen::Index a = 0; a < o; ++a) xo[a] = poses(g.measured[a], j) - mean[g.measured[a]];
        if (m > 0) {
          const Eigen::VectorXd xm = B * xo;
          for (Eigen::Index a = 0; a < m; ++a) x[g.unmeasured[a]] = mean[g.unmeasured[a]] + xm[a];
        }
        sum += x;
        scatter.noalias() += x * x.transpose();
      }
      const double count_g = static_cast<double>(g.poses.size());
      for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b < m; ++b) scatter(g.unmeasured[a], g.unmeasured[b]) += count_g * conditional(a, b);
    }
    const Eigen::VectorXd next_mean = sum / n;
    Eigen::MatrixXd next_cov = scatter / n - next_mean * next_mean.transpose();
    next_cov.diagonal() += floor;
    const double change = (next_cov - cov).cwiseAbs().maxCoeff() + (next_mean - mean).cwiseAbs().maxCoeff();
    mean = next_mean;
    cov = next_cov;
    if (change < 1e-10) break;
  }
  return GaussianPrior(mean, cov);
}

Eigen::VectorXd GaussianPrior::LogDensity(const Eigen::MatrixXd& X, const MeasuredDofs& measured) const {
  if (measured.complete()) return LogDensity(X);
  Eigen::VectorXd out(X.cols());
  for (const PatternGroup& g : GroupByPattern(measured, dimension(), X.cols())) {
    const Eigen::Index o = static_cast<Eigen::Index>(g.measured.size());
    Eigen::MatrixXd c_oo(o, o);
    for (Eigen::Index a = 0; a < o; ++a)
      for (Eigen::Index b = 0; b < o; ++b) c_oo(a, b) = covariance_(g.measured[a], g.measured[b]);
    const GaussianPrior marginal(Eigen::VectorXd(mean_(g.measured)), c_oo);
    Eigen::MatrixXd xo(o, static_cast<Eigen::Index>(g.poses.size()));
    for (std::size_t j = 0; j < g.poses.size(); ++j) xo.col(static_cast<Eigen::Index>(j)) = X.col(g.poses[j])(g.measured);
    const Eigen::VectorXd ld = marginal.LogDensity(xo);
    for (std::size_t j = 0; j < g.poses.size(); ++j) out[g.poses[j]] = ld[static_cast<Eigen::Index>(j)];
  }
  return out;
}

Eigen::VectorXd GaussianPrior::LogDensity(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  const Eigen::MatrixXd white = llt_.matrixL().solve(X.colwise() - mean_);
  const double c = -0.5 * (dimension() * std::log(2.0 * std::numbers::pi) + log_det_);
  return (c - 0.5 * white.colwise().squaredNorm().array()).matrix().transpose();
}

double GaussianPrior::NegLogDensity(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* gradient) const {
  const Eigen::VectorXd d = x - mean_;
  const Eigen::VectorXd solved = llt_.solve(d);
  if (gradient) *gradient = solved;
  return 0.5 * (dimension() * std::log(2.0 * std::numbers::pi) + log_det_ + d.dot(solved));
}

PcaSubspace PcaSubspace::Fit(const Eigen::MatrixXd& poses, int dimensions) {
  const int r = static_cast<int>(poses.rows());
  if (dimensions < 1 || dimensions > r || poses.cols() < 2) throw Error("PCA subspace: bad dimensions or too few poses");
  PcaSubspace p;
  p.mean = poses.rowwise().mean();
  const Eigen::MatrixXd centred = poses.colwise() - p.mean;
  const Eigen::MatrixXd cov = centred * centred.transpose() / static_cast<double>(poses.cols());
  const SymmetricEigen eig = DecomposeSymmetric(cov);
  p.basis = eig.vectors.leftCols(dimensions);
  p.variances = eig.values.head(dimensions);
  return p;
}

}  // namespace wavanim

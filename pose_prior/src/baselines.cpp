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

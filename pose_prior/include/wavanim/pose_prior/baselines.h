// Baseline priors for the poser's comparison (docs/pose_prior.md#baselines):
// a single full-covariance Gaussian, and a PCA subspace.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "wavanim/pose_prior/pose_set.h"

namespace wavanim {

// N(x; mu, Sigma) with Sigma the sample covariance plus `floor` on the
// diagonal (so constant DOFs do not make it singular).
class GaussianPrior {
 public:
  GaussianPrior() = default;
  GaussianPrior(Eigen::VectorXd mean, Eigen::MatrixXd covariance);  // throws Error if not positive definite
  static GaussianPrior Fit(const Eigen::MatrixXd& poses, const Eigen::VectorXd& floor);
  // The maximum-likelihood Gaussian of the measured DOFs (EM over the
  // unmeasured ones, docs/pose_prior.md#unmeasured-dofs), plus the floor.
  static GaussianPrior Fit(const Eigen::MatrixXd& poses, const MeasuredDofs& measured, const Eigen::VectorXd& floor);
  // ln N(x_o; mu_o, Sigma_oo) of each pose's measured DOFs.
  Eigen::VectorXd LogDensity(const Eigen::MatrixXd& X, const MeasuredDofs& measured) const;

  int dimension() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  double log_det() const { return log_det_; }

  Eigen::VectorXd LogDensity(const Eigen::Ref<const Eigen::MatrixXd>& X) const;
  // -ln p(x) and its gradient Sigma^-1 (x - mu).
  double NegLogDensity(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* gradient) const;

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  double log_det_ = 0.0;
};

// x ~ mean + basis * c: the top `dimensions` principal directions of the poses.
struct PcaSubspace {
  Eigen::VectorXd mean;
  Eigen::MatrixXd basis;      // r x d, orthonormal columns, largest variance first
  Eigen::VectorXd variances;  // d
  static PcaSubspace Fit(const Eigen::MatrixXd& poses, int dimensions);
  Eigen::VectorXd Project(const Eigen::VectorXd& x) const { return basis.transpose() * (x - mean); }
  Eigen::VectorXd Reconstruct(const Eigen::VectorXd& c) const { return mean + basis * c; }
};

}  // namespace wavanim

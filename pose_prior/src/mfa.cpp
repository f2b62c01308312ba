#include "wavanim/pose_prior/mfa.h"

#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

#include "wavanim/base/error.h"

namespace wavanim {

MfaModel::MfaModel(std::vector<MfaComponent> components) : components_(std::move(components)) {
  if (components_.empty()) throw Error("MFA: no components");
  dimension_ = static_cast<int>(components_[0].mean.size());
  factors_ = static_cast<int>(components_[0].factors.cols());
  const int r = dimension_, q = factors_, K = component_count();
  if (r < 1) throw Error("MFA: zero dimension");
  double total = 0.0;
  for (int k = 0; k < K; ++k) {
    const MfaComponent& c = components_[k];
    if (c.mean.size() != r || c.psi.size() != r || c.factors.rows() != r || c.factors.cols() != q)
      throw Error("MFA component " + std::to_string(k) + ": inconsistent sizes");
    if (!c.mean.allFinite() || !c.factors.allFinite() || !c.psi.allFinite() || !std::isfinite(c.weight))
      throw Error("MFA component " + std::to_string(k) + ": non-finite parameters");
    if ((c.psi.array() <= 0.0).any()) throw Error("MFA component " + std::to_string(k) + ": psi must be positive");
    if (!(c.weight > 0.0)) throw Error("MFA component " + std::to_string(k) + ": weight must be positive");
    total += c.weight;
  }
  inv_psi_.resize(K, r);
  inv_psi_mean_.resize(K, r);
  mean_quadratic_.resize(K);
  bt_.resize(static_cast<Eigen::Index>(K) * q, r);
  bt_mean_.resize(static_cast<Eigen::Index>(K) * q);
  log_norm_.resize(K);
  log_det_.resize(K);
  l_inv_t_.resize(K);
  m_inv_.resize(K);
  precision_factor_.resize(K);
  const double log_two_pi = std::log(2.0 * std::numbers::pi);
  for (int k = 0; k < K; ++k) {
    MfaComponent& c = components_[k];
    c.weight /= total;
    const Eigen::VectorXd inv_psi = c.psi.cwiseInverse();
    const Eigen::MatrixXd psi_inv_a = inv_psi.asDiagonal() * c.factors;  // r x q
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(q, q) + c.factors.transpose() * psi_inv_a;
    Eigen::LLT<Eigen::MatrixXd> llt(m);
    if (llt.info() != Eigen::Success) throw Error("MFA component " + std::to_string(k) + ": I + A^T Psi^-1 A is not positive definite");
    const Eigen::MatrixXd l = llt.matrixL();
    const Eigen::MatrixXd l_inv = l.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(q, q));
    l_inv_t_[k] = l_inv.transpose();
    m_inv_[k] = l_inv.transpose() * l_inv;
    const Eigen::MatrixXd b = psi_inv_a * l_inv.transpose();  // r x q
    inv_psi_.row(k) = inv_psi.transpose();
    inv_psi_mean_.row(k) = inv_psi.cwiseProduct(c.mean).transpose();
    mean_quadratic_[k] = c.mean.dot(inv_psi.cwiseProduct(c.mean));
    if (q > 0) {
      bt_.middleRows(static_cast<Eigen::Index>(k) * q, q) = b.transpose();
      bt_mean_.segment(static_cast<Eigen::Index>(k) * q, q) = b.transpose() * c.mean;
    }
    double log_det = c.psi.array().log().sum();
    for (int j = 0; j < q; ++j) log_det += 2.0 * std::log(l(j, j));
    log_det_[k] = log_det;
    log_norm_[k] = std::log(c.weight) - 0.5 * (r * log_two_pi + log_det);
    // Sigma^-1 = Psi^-1 - B B^T, factored as U^T U.
    Eigen::MatrixXd precision = -b * b.transpose();
    precision.diagonal() += inv_psi;
    Eigen::LLT<Eigen::MatrixXd> precision_llt(precision);
    if (precision_llt.info() != Eigen::Success) throw Error("MFA component " + std::to_string(k) + ": precision is not positive definite");
    precision_factor_[k] = precision_llt.matrixU();
  }
}

void MfaModel::Responsibilities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& weights, Workspace& w) const {
  NegLogDensity(x, nullptr, w);  // leaves exp(l_k - max l) in w.weights
  weights = w.weights / w.weights.sum();
}

void MfaModel::ComponentLogDensities(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& log_density,
                                     Eigen::MatrixXd& projection) const {
  const int K = component_count(), q = factors_;
  // Mahalanobis distance by Woodbury: d^T Psi^-1 d - |B^T d|^2, with
  // d^T Psi^-1 d = sum x^2/psi - 2 x.mu/psi + mu^T Psi^-1 mu.
  log_density.noalias() = inv_psi_ * X.array().square().matrix();
  log_density.noalias() -= 2.0 * inv_psi_mean_ * X;
  log_density.colwise() += mean_quadratic_;
  projection.noalias() = bt_ * X;
  projection.colwise() -= bt_mean_;
  for (int k = 0; k < K; ++k) {
    if (q > 0) log_density.row(k) -= projection.middleRows(static_cast<Eigen::Index>(k) * q, q).colwise().squaredNorm();
  }
  log_density = log_density.cwiseMax(0.0);  // rounding can make tiny distances negative
  log_density *= -0.5;
  log_density.colwise() += log_norm_;
}

Eigen::VectorXd MfaModel::LogDensity(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  Eigen::MatrixXd log_density, projection;
  ComponentLogDensities(X, log_density, projection);
  Eigen::VectorXd out(X.cols());
  for (Eigen::Index n = 0; n < X.cols(); ++n) {
    const double m = log_density.col(n).maxCoeff();
    out[n] = m + std::log((log_density.col(n).array() - m).exp().sum());
  }
  return out;
}

double MfaModel::NegLogDensity(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* gradient,
                               Workspace& w) const {
  const int K = component_count(), q = factors_;
  w.projection.noalias() = bt_ * x;
  w.projection -= bt_mean_;
  w.quadratic.noalias() = inv_psi_ * x.cwiseAbs2();
  w.quadratic.noalias() -= 2.0 * (inv_psi_mean_ * x);
  w.quadratic += mean_quadratic_;
  for (int k = 0; k < K; ++k)
    if (q > 0) w.quadratic[k] -= w.projection.segment(static_cast<Eigen::Index>(k) * q, q).squaredNorm();
  w.weights = log_norm_ - 0.5 * w.quadratic.cwiseMax(0.0);  // log pi_k N_k(x)
  const double m = w.weights.maxCoeff();
  w.weights = (w.weights.array() - m).exp();
  const double sum = w.weights.sum();
  const double neg_log_p = -(m + std::log(sum));
  if (gradient) {
    // Responsibilities below e^-40 of the largest change nothing in double: skipped.
    w.weights /= sum;
    for (int k = 0; k < K; ++k)
      if (w.weights[k] < 1e-18) w.weights[k] = 0.0;
    // sum_k w_k (Psi_k^-1 (x - mu_k) - B_k B_k^T (x - mu_k))
    w.weighted_projection.resize(w.projection.size());
    for (int k = 0; k < K; ++k)
      if (q > 0) w.weighted_projection.segment(static_cast<Eigen::Index>(k) * q, q) = w.weights[k] * w.projection.segment(static_cast<Eigen::Index>(k) * q, q);
    gradient->noalias() = (inv_psi_.transpose() * w.weights).cwiseProduct(x);
    gradient->noalias() -= inv_psi_mean_.transpose() * w.weights;
    if (q > 0) gradient->noalias() -= bt_.transpose() * w.weighted_projection;
  }
  return neg_log_p;
}

}  // namespace wavanim

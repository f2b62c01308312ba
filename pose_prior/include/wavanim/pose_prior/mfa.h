// A Mixture of Factor Analyzers over pose vectors (docs/pose_prior.md):
//
//   p(x) = sum_k pi_k N(x; mu_k, Sigma_k),   Sigma_k = A_k A_k^T + Psi_k
//
// with A_k (r x q) the factor loadings and Psi_k diagonal. The model keeps,
// per component, the terms that make evaluation O(K r q) (Woodbury and the
// matrix determinant lemma, with M_k = I + A_k^T Psi_k^-1 A_k = L_k L_k^T):
//
//   Sigma_k^-1   = Psi_k^-1 - B_k B_k^T,          B_k = Psi_k^-1 A_k L_k^-T  (r x q)
//   log|Sigma_k| = sum_i log psi_ki + 2 sum_j log L_k,jj
//   E[z | x]     = L_k^-T B_k^T (x - mu_k)
//
// stacked over components so that a block of poses is evaluated with a few
// matrix products.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace wavanim {

struct MfaComponent {
  double weight = 1.0;      // pi_k
  Eigen::VectorXd mean;     // mu_k (r)
  Eigen::MatrixXd factors;  // A_k (r x q)
  Eigen::VectorXd psi;      // diagonal of Psi_k (r), > 0
};

class MfaModel {
 public:
  MfaModel() = default;
  // Validates (equal sizes, finite values, psi > 0, weights > 0) and
  // precomputes; weights are normalised. Throws wavanim::Error.
  explicit MfaModel(std::vector<MfaComponent> components);

  int dimension() const { return dimension_; }
  int component_count() const { return static_cast<int>(components_.size()); }
  int factor_count() const { return factors_; }
  const std::vector<MfaComponent>& components() const { return components_; }
  double log_det(int k) const { return log_det_[k]; }

  // Per-component log(pi_k N_k(x)) for the columns of X (r x N) into
  // `log_density` (K x N), and the projections B_k^T (x - mu_k) into
  // `projection` (K q x N, rows k q .. k q + q - 1 for component k).
  void ComponentLogDensities(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::MatrixXd& log_density,
                             Eigen::MatrixXd& projection) const;

  // log p(x) of each column.
  Eigen::VectorXd LogDensity(const Eigen::Ref<const Eigen::MatrixXd>& X) const;

  // Buffers for NegLogDensity, so that the poser's inner loop allocates nothing.
  struct Workspace {
    Eigen::VectorXd projection, quadratic, weights, weighted_projection;
  };
  // -ln p(x), and its gradient sum_k w_k Sigma_k^-1 (x - mu_k) with w_k the
  // posterior responsibilities, when `gradient` is not null.
  double NegLogDensity(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* gradient, Workspace& workspace) const;

  // Posterior responsibilities w_k(x) = pi_k N_k(x) / p(x) into `weights` (K).
  void Responsibilities(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& weights, Workspace& workspace) const;

  // U_k, upper triangular with U_k^T U_k = Sigma_k^-1: the whitening of
  // component k, for the poser's residual form (docs/pose_prior.md#residuals):
  // r_k = sqrt(w_k) U_k (x - mu_k) with responsibilities w_k frozen.
  const Eigen::MatrixXd& precision_factor(int k) const { return precision_factor_[k]; }

  // E[z | x] = L_k^-T * projection_k.
  const Eigen::MatrixXd& posterior_factor_map(int k) const { return l_inv_t_[k]; }
  // M_k^-1 (q x q): Cov[z | x] for component k.
  const Eigen::MatrixXd& posterior_covariance(int k) const { return m_inv_[k]; }

 private:
  int dimension_ = 0, factors_ = 0;
  std::vector<MfaComponent> components_;
  std::vector<double> log_det_;
  Eigen::MatrixXd inv_psi_;        // K x r: 1 / psi_k
  Eigen::MatrixXd inv_psi_mean_;   // K x r: mu_k / psi_k
  Eigen::VectorXd mean_quadratic_; // K: mu_k^T Psi_k^-1 mu_k
  Eigen::MatrixXd bt_;             // K q x r: stacked B_k^T
  Eigen::VectorXd bt_mean_;        // K q: B_k^T mu_k
  Eigen::VectorXd log_norm_;       // K: log pi_k - (r log 2 pi + log|Sigma_k|) / 2
  std::vector<Eigen::MatrixXd> l_inv_t_, m_inv_, precision_factor_;
};

}  // namespace wavanim

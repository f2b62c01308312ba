// Training a Mixture of Factor Analyzers by EM (Ghahramani & Hinton 1997),
// docs/pose_prior.md#training.
//
// - Initialisation: k-means++ on a subsample (several restarts, the lowest
//   inertia kept), then per cluster a probabilistic-PCA fit.
// - E-step: log-domain responsibilities (log-sum-exp) from the Woodbury form
//   of MfaModel, over blocks of poses, split across threads; per-thread
//   sufficient statistics are added in thread order, so results are
//   deterministic for a given seed and thread count.
// - M-step: the joint update of [A_k mu_k] with the augmented factor
//   [z; 1], then Psi_k, floored at max(floor_fraction * var_i, floor_abs).
// - A component whose responsibility mass falls below q + 2 poses is
//   re-seeded at the worst-explained pose (documented: the log-likelihood is
//   monotone over iterations without a re-seed).
// - Stops when the relative change of the mean log-likelihood per pose is
//   below `tolerance`, or after `max_iterations`.
// - Optionally (ensemble R > 1) R mixtures from R seeds, averaged:
//   p = (1/R) sum_m p_m, itself a mixture of R K components.
// - Optionally (background_weight w > 0) the trained mixture is then made
//   defensive: p = (1 - w) p_MFA + w p_global, the extra component the
//   factor analyzer (K = 1) of all poses (docs/pose_prior.md#background).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "wavanim/pose_prior/mfa.h"
#include "wavanim/pose_prior/pose_set.h"

namespace wavanim {

struct EmIteration {
  int iteration = 0;
  double mean_log_likelihood = 0.0;  // of the model entering this iteration, per pose
  double seconds = 0.0;
  int reseeded = 0;
};

struct EmOptions {
  int components = 70;
  int factors = 5;
  int max_iterations = 100;
  double tolerance = 1e-5;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all hardware threads
  int kmeans_restarts = 3;
  int kmeans_iterations = 10;
  int kmeans_sample = 50000;
  double psi_floor_fraction = 1e-3;
  double psi_floor_absolute = 1.9e-5;  // (0.25 degree)^2 in rad^2
  double background_weight = 0.0;      // w of the global component, in [0, 1); 0: none
  // Members trained from seeds seed, seed + 1, ... and averaged into one
  // mixture of ensemble * components (docs/pose_prior.md#ensemble): EM's
  // local optimum depends on its start, and the average varies less.
  int ensemble = 1;
  std::function<void(const EmIteration&)> progress;
};

struct EmResult {
  MfaModel model;
  std::vector<EmIteration> history;
  bool converged = false;
};

// `poses` is r x N, one pose per column. Throws wavanim::Error if N < K.
EmResult TrainMfa(const Eigen::MatrixXd& poses, const EmOptions& options);

// The same with some DOFs of some poses unmeasured (`measured`, e.g. from a
// retargeted skeleton that lacks joints): they are marginalised, latent like
// the factors z, not read (docs/pose_prior.md#unmeasured-dofs).
EmResult TrainMfa(const Eigen::MatrixXd& poses, const MeasuredDofs& measured, const EmOptions& options);

// The k-means++ / PPCA initial model.
MfaModel InitializeMfa(const Eigen::MatrixXd& poses, const EmOptions& options);

// One EM iteration from `model`: returns the updated model; `info` gets the
// mean log-likelihood of `model` and the number of re-seeded components.
MfaModel EmStep(const MfaModel& model, const Eigen::MatrixXd& poses, const EmOptions& options, EmIteration* info);

// The per-DOF floor on psi (and on the Gaussian baseline's variances):
// max(psi_floor_fraction * variance_i, psi_floor_absolute).
Eigen::VectorXd VarianceFloor(const Eigen::MatrixXd& poses, const EmOptions& options);
// The variances over the measured values of each DOF only.
Eigen::VectorXd VarianceFloor(const Eigen::MatrixXd& poses, const MeasuredDofs& measured, const EmOptions& options);

// The poses with each unmeasured value replaced by its DOF's measured mean
// (the k-means start of training with unmeasured DOFs).
Eigen::MatrixXd FillWithMeasuredMeans(const Eigen::MatrixXd& poses, const MeasuredDofs& measured);

// The poses with each unmeasured value replaced by its expectation under
// `model` given the pose's measured DOFs, E[x_m | x_o] = sum_k p(k | x_o)
// (mu_k,m + A_k,m E[z | x_o, k]): for the baselines that need whole poses.
Eigen::MatrixXd FillUnmeasured(const MfaModel& model, const Eigen::MatrixXd& poses, const MeasuredDofs& measured);

// One factor analyzer (K = 1) fitted by probabilistic PCA to `poses`: the
// local-PCA prior of LPCA (Chai & Hodgins 2005) when given a pose's nearest
// neighbours.
MfaModel FitFactorAnalyzer(const Eigen::MatrixXd& poses, int factors, const Eigen::VectorXd& floor);

// The defensive mixture (1 - weight) model + weight * background: K + 1
// components. TrainMfa's background is the maximum-likelihood factor analyzer
// of all poses (EM with K = 1, the model's q). A pose unlike every training
// cluster (another subject's) keeps at least weight * p_background instead of
// the far tail of the nearest cluster. Throws unless 0 < weight < 1 and the
// background has the model's dimension and factor count.
MfaModel WithBackgroundComponent(const MfaModel& model, MfaComponent background, double weight);

// Mean log-likelihood per pose.
double MeanLogLikelihood(const MfaModel& model, const Eigen::MatrixXd& poses, int threads = 0);
// Of the measured DOFs of each pose (the model's marginal on them).
double MeanLogLikelihood(const MfaModel& model, const Eigen::MatrixXd& poses, const MeasuredDofs& measured, int threads = 0);

}  // namespace wavanim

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
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "wavanim/pose_prior/mfa.h"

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
  std::function<void(const EmIteration&)> progress;
};

struct EmResult {
  MfaModel model;
  std::vector<EmIteration> history;
  bool converged = false;
};

// `poses` is r x N, one pose per column. Throws wavanim::Error if N < K.
EmResult TrainMfa(const Eigen::MatrixXd& poses, const EmOptions& options);

// The k-means++ / PPCA initial model.
MfaModel InitializeMfa(const Eigen::MatrixXd& poses, const EmOptions& options);

// One EM iteration from `model`: returns the updated model; `info` gets the
// mean log-likelihood of `model` and the number of re-seeded components.
MfaModel EmStep(const MfaModel& model, const Eigen::MatrixXd& poses, const EmOptions& options, EmIteration* info);

// The per-DOF floor on psi (and on the Gaussian baseline's variances):
// max(psi_floor_fraction * variance_i, psi_floor_absolute).
Eigen::VectorXd VarianceFloor(const Eigen::MatrixXd& poses, const EmOptions& options);

// One factor analyzer (K = 1) fitted by probabilistic PCA to `poses`: the
// local-PCA prior of LPCA (Chai & Hodgins 2005) when given a pose's nearest
// neighbours.
MfaModel FitFactorAnalyzer(const Eigen::MatrixXd& poses, int factors, const Eigen::VectorXd& floor);

// Mean log-likelihood per pose.
double MeanLogLikelihood(const MfaModel& model, const Eigen::MatrixXd& poses, int threads = 0);

}  // namespace wavanim

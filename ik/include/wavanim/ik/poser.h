// The MAP poser (docs/poser.md): the most probable pose under a pose prior
// that satisfies a set of constraints,
//
//   argmin_x  sum_c w_type(c) w_c 1/2 |r_c(x)|^2  +  lambda (-ln p(x_pose))   s.t. l <= x <= u
//
// x: every channel of the skeleton (root translation and rotation free,
// unbounded; the pose DOFs bounded by the prior's limits, else the channel
// limits); p: the MFA prior, whose responsibilities are frozen per
// iteration for the Gauss-Newton matrix while the true energy decides
// acceptance (bounded_lm.h). lambda = 0, or no prior, is plain bounded IK.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wavanim/ik/bounded_lm.h"
#include "wavanim/ik/constraints.h"
#include "wavanim/pose_prior/prior_asset.h"

namespace wavanim {

// Weights per constraint type; the defaults are the paper's (1, 1000, 10, 100)
// for distance, orientation, fixed and prior, with point constraints at 1.
struct PoserWeights {
  double point = 1.0;
  double distance = 1.0;
  double orientation = 1000.0;
  double fixed = 10.0;
  double look_at = 10.0;
  double depth = 1.0;
  double prior = 100.0;
};

struct PoserOptions {
  PoserWeights weights;
  LmOptions lm;
  ScreenCamera camera;
  // LM iterations the starts of SolveFromStarts share (0: no limit): the
  // first start runs as one Solve does (lm.max_iterations), the later ones
  // get what the earlier ones left of this, each still capped by
  // lm.max_iterations. Deterministic, unlike a time budget; it bounds the
  // slowest cold solves, whose starts each run long (screen constraints: a
  // tenth reach the cap).
  int start_iteration_budget = 30;
};

// Component-mean starts a cold solve tries (Poser::SolveCold). On held-out CMU
// subjects a single start ended in a worse local minimum than the solve from
// the true pose in a quarter of the six-point cases; the best of three
// starts took the MFA's mean joint error from 4.21 to 3.55 cm (eval-poser
// --folds, 150 poses per fold; ten starts: 3.56), and from 4.27 to 3.99 cm
// on all 2 147 poses with the default iteration budget (docs/poser.md#starts).
inline constexpr int kDefaultColdStarts = 3;

struct PoseSolution {
  std::vector<float> values;  // one per skeleton channel
  int start = 0;              // which start it came from (SolveFromStarts)
  LmResult lm;  // of that start's solve
  double energy = 0.0;
  double prior_energy = 0.0;          // -ln p of the solution (0 without a prior)
  double max_point_residual_mm = 0.0; // largest 3D point / fixed constraint miss
};

class Poser {
 public:
  // `prior` may be null (plain IK). Throws wavanim::Error if the skeleton has
  // quaternion or scale channels, or if the prior's DOF layout does not match.
  Poser(std::shared_ptr<const Skeleton> skeleton, std::shared_ptr<const PriorAsset> prior);

  const Skeleton& skeleton() const { return *skeleton_; }
  // Throws wavanim::Error naming the first invalid constraint.
  void SetConstraints(std::vector<Constraint> constraints);
  const std::vector<Constraint>& constraints() const { return constraints_; }

  // Solve from `initial` (one value per channel; projected into the bounds).
  PoseSolution Solve(std::span<const float> initial, const PoserOptions& options);

  // The start the paper uses: `current` with its pose DOFs replaced by the
  // prior component mean of lowest constraint energy (current if no prior),
  // each mean first placed on the 3D point and fixed targets by a rigid move
  // of the root (AlignRootToPoints; the root of `current` when there are none).
  std::vector<float> BestComponentMeanStart(std::span<const float> current, const PoserOptions& options);
  // The `count` best of those starts, lowest constraint energy first (the
  // first is BestComponentMeanStart's).
  std::vector<std::vector<float>> ComponentMeanStarts(std::span<const float> current, const PoserOptions& options, int count);

  // Solves from each start and keeps the solution of lowest energy (the
  // earlier start on a tie). The energy is multimodal (a mixture prior, and
  // poses that meet the constraints in several ways), so a few starts find
  // lower minima than one. Throws as Solve does; `starts` must not be empty.
  PoseSolution SolveFromStarts(std::span<const std::vector<float>> starts, const PoserOptions& options);

  // The cold solve: SolveFromStarts over ComponentMeanStarts(current, options, starts).
  PoseSolution SolveCold(std::span<const float> current, const PoserOptions& options, int starts = kDefaultColdStarts);

  // Optimisation in a PCA subspace (a baseline): the pose DOFs are held to
  // mean + basis c by the penalty stiffness/2 |(I - basis basis^T)(x_pose - mean)|^2
  // (null to remove). The subspace must have the prior layout's dimension.
  void SetSubspace(std::shared_ptr<const PcaSubspace> subspace, double stiffness = 1e6);

  // The channel index of each pose DOF (the prior's layout order), or empty without a prior.
  const std::vector<int>& pose_channels() const { return pose_channel_; }

  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

 private:
  friend class PoserProblem;
  std::shared_ptr<const Skeleton> skeleton_;
  std::shared_ptr<const PriorAsset> prior_;
  std::vector<int> pose_channel_;  // prior DOF i -> channel index
  std::vector<Constraint> constraints_;
  Eigen::VectorXd lower_, upper_;
  std::vector<Eigen::MatrixXd> component_precision_;  // Sigma_k^-1
  std::shared_ptr<const PcaSubspace> subspace_;
  Eigen::MatrixXd subspace_complement_;                // stiffness * (I - B B^T)
  LmWorkspace workspace_;
};

}  // namespace wavanim

#include "wavanim/ik/poser.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "wavanim/base/error.h"
#include "wavanim/ik/root_alignment.h"

namespace wavanim {

namespace {
double TypeWeight(const PoserWeights& w, ConstraintType t) {
  switch (t) {
    case ConstraintType::kPoint: return w.point;
    case ConstraintType::kDistance: return w.distance;
    case ConstraintType::kOrientation: return w.orientation;
    case ConstraintType::kFixed: return w.fixed;
    case ConstraintType::kLookAt: return w.look_at;
    case ConstraintType::kDepth: return w.depth;
  }
  return 1.0;
}
constexpr double kFrozenWeightThreshold = 1e-6;
}  // namespace

// The energy of docs/poser.md as a BoundedProblem over all channel values.
class PoserProblem : public BoundedProblem {
 public:
  PoserProblem(Poser& poser, const PoserOptions& options)
      : poser_(poser), options_(options), fk_(*poser.skeleton_), values_(poser.skeleton_->channels.size()) {
    const int n = poser.skeleton_->channel_count();
    ja_.resize(3, n);
    jb_.resize(3, n);
    for (int m = 1; m <= 3; ++m) jc_[m].resize(m, n);  // one per residual size: no allocation per evaluation
    if (poser.prior_) {
      pose_.resize(static_cast<Eigen::Index>(poser.pose_channel_.size()));
      prior_gradient_.resize(pose_.size());
      prior_hessian_.resize(pose_.size(), pose_.size());
      const std::vector<int>& pc = poser.pose_channel_;
      pose_channels_contiguous_ = !pc.empty();
      for (std::size_t i = 1; i < pc.size(); ++i) pose_channels_contiguous_ = pose_channels_contiguous_ && pc[i] == pc[0] + static_cast<int>(i);
    }
    columns_.reserve(static_cast<std::size_t>(n));
  }

  double Evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* gradient, Eigen::MatrixXd* gn) override {
    for (Eigen::Index i = 0; i < x.size(); ++i) values_[static_cast<std::size_t>(i)] = static_cast<float>(x[i]);
    fk_.SetPose(values_);
    if (gradient) {
      gradient->setZero();
      gn->setZero();
    }
    double energy = 0.0;
    max_point_mm_ = 0.0;
    for (const Constraint& c : poser_.constraints_) {
      const int m = ResidualCount(c);
      Eigen::Map<Eigen::VectorXd> r(residual_, m);
      Eigen::MatrixXd& jc = jc_[m];
      EvaluateConstraint(c, fk_, options_.camera, r, gradient ? &jc : nullptr, ja_, jb_);
      const double w = TypeWeight(options_.weights, c.type) * c.weight;
      energy += 0.5 * w * r.squaredNorm();
      if (IsWorldPointTarget(c)) max_point_mm_ = std::max(max_point_mm_, 10.0 * r.norm());  // residuals are in cm
      if (gradient) AccumulateConstraint(jc, r, w, *gradient, *gn);
    }
    if (poser_.subspace_) {
      // stiffness/2 |P (x_pose - mean)|^2 with P = I - B B^T (a projector, so P^T P = P).
      const std::vector<int>& pc = poser_.pose_channel_;
      for (std::size_t i = 0; i < pc.size(); ++i) pose_[static_cast<Eigen::Index>(i)] = x[pc[i]] - poser_.subspace_->mean[static_cast<Eigen::Index>(i)];
      const Eigen::VectorXd force = poser_.subspace_complement_ * pose_;
      energy += 0.5 * pose_.dot(force);
      if (gradient) {
        for (std::size_t i = 0; i < pc.size(); ++i) {
          (*gradient)[pc[i]] += force[static_cast<Eigen::Index>(i)];
          for (std::size_t j = 0; j < pc.size(); ++j)
            (*gn)(pc[i], pc[j]) += poser_.subspace_complement_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        }
      }
    }
    prior_energy_ = 0.0;
    const double lambda = options_.weights.prior;
    if (poser_.prior_ && lambda > 0) {
      const MfaModel& mfa = poser_.prior_->mfa;
      for (std::size_t i = 0; i < poser_.pose_channel_.size(); ++i) pose_[static_cast<Eigen::Index>(i)] = x[poser_.pose_channel_[i]];
      prior_energy_ = mfa.NegLogDensity(pose_, gradient ? &prior_gradient_ : nullptr, workspace_);
      energy += lambda * prior_energy_;
      if (gradient) {
        // Gradient exact; Gauss-Newton matrix with the responsibilities frozen:
        // lambda sum_k w_k Sigma_k^-1 on the pose DOFs.
        const Eigen::VectorXd& weights = workspace_.weights;  // normalised by NegLogDensity
        for (std::size_t i = 0; i < poser_.pose_channel_.size(); ++i)
          (*gradient)[poser_.pose_channel_[i]] += lambda * prior_gradient_[static_cast<Eigen::Index>(i)];
        // Summed densely first (vectorised), then added to the pose DOFs' block
        // (one contiguous block when the pose channels are, as for BVH and ASF
        // skeletons: every channel after the root's).
        prior_hessian_.setZero();
        for (int k = 0; k < mfa.component_count(); ++k)
          if (weights[k] >= kFrozenWeightThreshold) prior_hessian_.noalias() += (lambda * weights[k]) * poser_.component_precision_[k];
        const std::vector<int>& pc = poser_.pose_channel_;
        const Eigen::Index r = static_cast<Eigen::Index>(pc.size());
        if (pose_channels_contiguous_) {
          gn->block(pc[0], pc[0], r, r) += prior_hessian_;
        } else {
          for (Eigen::Index j = 0; j < r; ++j)
            for (Eigen::Index i = 0; i < r; ++i) (*gn)(pc[static_cast<std::size_t>(i)], pc[static_cast<std::size_t>(j)]) += prior_hessian_(i, j);
        }
      }
    }
    return energy;
  }

  double prior_energy() const { return prior_energy_; }

  // gradient += w J^T r and H += w J^T J over the channels J touches only: a
  // constraint depends on the chains above its points (a hand: about a third
  // of a body's channels), so the outer product skips the zero columns.
  void AccumulateConstraint(const Eigen::MatrixXd& jc, const Eigen::Ref<const Eigen::VectorXd>& r, double w, Eigen::VectorXd& gradient,
                            Eigen::MatrixXd& gn) {
    columns_.clear();
    for (Eigen::Index c = 0; c < jc.cols(); ++c)
      if ((jc.col(c).array() != 0.0).any()) columns_.push_back(c);
    for (const Eigen::Index a : columns_) {
      gradient[a] += w * jc.col(a).dot(r);
      for (const Eigen::Index b : columns_) gn(a, b) += w * jc.col(a).dot(jc.col(b));
    }
  }
  double max_point_mm() const { return max_point_mm_; }

 private:
  Poser& poser_;
  const PoserOptions& options_;
  FkJacobian fk_;
  std::vector<float> values_;
  double residual_[3];
  Eigen::Matrix<double, 3, Eigen::Dynamic> ja_, jb_;
  std::array<Eigen::MatrixXd, 4> jc_;
  Eigen::VectorXd pose_, prior_gradient_;
  Eigen::MatrixXd prior_hessian_;  // lambda sum_k w_k Sigma_k^-1 over the pose DOFs
  bool pose_channels_contiguous_ = false;
  std::vector<Eigen::Index> columns_;  // the nonzero Jacobian columns of the current constraint
  MfaModel::Workspace workspace_;
  double prior_energy_ = 0.0, max_point_mm_ = 0.0;
};

Poser::Poser(std::shared_ptr<const Skeleton> skeleton, std::shared_ptr<const PriorAsset> prior)
    : skeleton_(std::move(skeleton)), prior_(std::move(prior)) {
  const Skeleton& s = *skeleton_;
  const int n = s.channel_count();
  lower_ = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  upper_ = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  for (int c = 0; c < n; ++c) {
    const Channel& ch = s.channels[c];
    if (IsQuaternion(ch.type) || IsScale(ch.type))
      throw Error("the poser drives Euler and translation channels; joint '" + s.joints[ch.joint].name + "' has " +
                  std::string(ChannelTypeName(ch.type)));
    if (ch.has_limits) lower_[c] = ch.lower, upper_[c] = ch.upper;
  }
  if (prior_) {
    const PoseLayout layout = PoseLayout::FromSkeleton(s);
    if (!layout.SameLayout(prior_->layout))
      throw Error("the prior is for another skeleton (" + std::to_string(prior_->layout.size()) + " DOFs, this skeleton has " +
                  std::to_string(layout.size()) + ")");
    for (int i = 0; i < layout.size(); ++i) {
      const int c = layout.dofs()[i].channel;
      pose_channel_.push_back(c);
      const PoseDof& dof = prior_->layout.dofs()[i];
      if (dof.has_limits) lower_[c] = dof.lower, upper_[c] = dof.upper;
    }
    for (int k = 0; k < prior_->mfa.component_count(); ++k) {
      const Eigen::MatrixXd& u = prior_->mfa.precision_factor(k);
      component_precision_.push_back(u.transpose() * u);
    }
  }
}

void Poser::SetSubspace(std::shared_ptr<const PcaSubspace> subspace, double stiffness) {
  if (subspace && (!prior_ || subspace->mean.size() != static_cast<Eigen::Index>(pose_channel_.size())))
    throw Error("a PCA subspace needs a prior layout of the same dimension");
  subspace_ = std::move(subspace);
  if (subspace_) {
    const Eigen::Index r = subspace_->mean.size();
    subspace_complement_ = stiffness * (Eigen::MatrixXd::Identity(r, r) - subspace_->basis * subspace_->basis.transpose());
  }
}

void Poser::SetConstraints(std::vector<Constraint> constraints) {
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const std::string problem = ValidateConstraint(constraints[i], skeleton_->joint_count());
    if (!problem.empty()) throw Error("constraint " + std::to_string(i) + ": " + problem);
  }
  constraints_ = std::move(constraints);
}

PoseSolution Poser::Solve(std::span<const float> initial, const PoserOptions& options) {
  if (static_cast<int>(initial.size()) != skeleton_->channel_count()) throw Error("initial pose: one value per channel expected");
  if (constraints_.empty() && !(prior_ && options.weights.prior > 0)) throw Error("nothing to solve: no constraints and no prior");
  Eigen::VectorXd x(initial.size());
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (!std::isfinite(initial[i])) throw Error("initial pose has a non-finite value");
    x[static_cast<Eigen::Index>(i)] = initial[i];
  }
  PoserProblem problem(*this, options);
  PoseSolution out;
  out.lm = SolveBoundedLm(problem, x, lower_, upper_, options.lm, workspace_);
  out.energy = problem.Evaluate(x, nullptr, nullptr);
  out.prior_energy = problem.prior_energy();
  out.max_point_residual_mm = problem.max_point_mm();
  out.values.resize(initial.size());
  for (std::size_t i = 0; i < initial.size(); ++i) out.values[i] = static_cast<float>(x[static_cast<Eigen::Index>(i)]);
  return out;
}

std::vector<float> Poser::BestComponentMeanStart(std::span<const float> current, const PoserOptions& options) {
  return ComponentMeanStarts(current, options, 1).front();
}

std::vector<std::vector<float>> Poser::ComponentMeanStarts(std::span<const float> current, const PoserOptions& options, int count) {
  if (count < 1) throw Error("ComponentMeanStarts: at least one start");
  if (!prior_) return {std::vector<float>(current.begin(), current.end())};
  PoserOptions constraints_only = options;
  constraints_only.weights.prior = 0.0;
  PoserProblem problem(*this, constraints_only);
  // Each mean is placed on the 3D point targets before it is scored: a mean
  // is a shape, and where it stands says nothing about it.
  std::vector<BodyPoint> points;
  std::vector<glm::dvec3> targets;
  PointTargets(constraints_, points, targets);
  std::vector<std::pair<double, std::vector<float>>> scored;
  std::vector<float> candidate(current.size());
  Eigen::VectorXd x(current.size());
  for (const MfaComponent& c : prior_->mfa.components()) {
    std::copy(current.begin(), current.end(), candidate.begin());
    for (std::size_t i = 0; i < pose_channel_.size(); ++i) {
      const int channel = pose_channel_[i];
      candidate[static_cast<std::size_t>(channel)] = static_cast<float>(std::clamp(c.mean[static_cast<Eigen::Index>(i)], lower_[channel], upper_[channel]));
    }
    AlignRootToPoints(*skeleton_, candidate, points, targets);
    for (std::size_t i = 0; i < current.size(); ++i) x[static_cast<Eigen::Index>(i)] = candidate[i];
    x = x.cwiseMax(lower_).cwiseMin(upper_);
    const double e = problem.Evaluate(x, nullptr, nullptr);
    for (std::size_t i = 0; i < current.size(); ++i) candidate[i] = static_cast<float>(x[static_cast<Eigen::Index>(i)]);
    scored.emplace_back(e, candidate);
  }
  // Stable: equal energies keep the components' order.
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::vector<float>> starts;
  for (int i = 0; i < std::min<int>(count, static_cast<int>(scored.size())); ++i) starts.push_back(std::move(scored[static_cast<std::size_t>(i)].second));
  return starts;
}

PoseSolution Poser::SolveFromStarts(std::span<const std::vector<float>> starts, const PoserOptions& options) {
  if (starts.empty()) throw Error("SolveFromStarts: no start");
  PoseSolution best = Solve(starts[0], options);
  // What the starts so far left of the iteration budget goes to the next
  // ones, each capped as one solve is; a start is not begun on fewer than
  // kMinimumStartIterations.
  constexpr int kMinimumStartIterations = 5;
  int left = options.start_iteration_budget > 0 ? options.start_iteration_budget - best.lm.iterations : std::numeric_limits<int>::max();
  for (std::size_t i = 1; i < starts.size() && left >= kMinimumStartIterations; ++i) {
    PoserOptions capped = options;
    capped.lm.max_iterations = std::min(options.lm.max_iterations, left);
    PoseSolution other = Solve(starts[i], capped);
    left -= other.lm.iterations;
    if (other.energy < best.energy) {
      best = std::move(other);
      best.start = static_cast<int>(i);
    }
  }
  return best;
}

PoseSolution Poser::SolveCold(std::span<const float> current, const PoserOptions& options, int starts) {
  return SolveFromStarts(ComponentMeanStarts(current, options, starts), options);
}

}  // namespace wavanim

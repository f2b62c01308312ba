// Poser microbenchmarks (issue: <= 1 ms median and <= 3 ms p99 per cold
// solve, <= 0.3 ms per warm drag step, one core). The built-in walk and an
// MFA trained on it (K = 10, q = 5, the eval-poser defaults); eval-poser
// measures the same solves on held-out CMU subjects. Baselines in the same
// run: plain bounded IK (lambda = 0), and, when the build finds Ceres
// (libceres-dev), the same energy, start and bounds minimised by Ceres.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/ik/poser.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/pose_prior/pose_set.h"
#include "wavanim/pose_prior/prior_asset.h"

#ifdef WAVANIM_HAVE_CERES
#include <ceres/ceres.h>
#endif

namespace wavanim {
namespace {

struct PoserFixture {
  ImportedClip clip;
  std::shared_ptr<const PriorAsset> prior;
  std::vector<int> six;  // shoulders, hands, feet
};

const PoserFixture& Fixture() {
  static const PoserFixture f = [] {
    PoserFixture x;
    x.clip = MakeSyntheticWalk({.frames = 1200});
    const PoseSet set = ExtractPoses({&x.clip.clip});
    EmOptions em;
    em.components = 10;
    em.factors = 5;
    em.max_iterations = 20;
    x.prior = std::make_shared<PriorAsset>(MakePriorAsset(set, TrainMfa(set.poses, em).model, 0.0, 0.5));
    for (int c = 0; c < 6; ++c)
      if (x.clip.clip.skeleton->channels[c].joint != 0) std::abort();  // BM_PoserColdSolve places the root by its first six channels
    for (const char* name : {"LeftArm", "RightArm", "LeftHand", "RightHand", "LeftFoot", "RightFoot"}) x.six.push_back(x.clip.clip.skeleton->FindJoint(name));
    return x;
  }();
  return f;
}

std::vector<Constraint> PointConstraints(const FkJacobian& fk, const std::vector<int>& joints) {
  std::vector<Constraint> out;
  for (const int j : joints) {
    Constraint c;
    c.a.joint = j;
    c.target = fk.PointPosition(j);
    out.push_back(c);
  }
  return out;
}

// The next cold case (frames 7 apart, `frame` advances): six 3D points of that
// frame as constraints, and the current pose: zero with the root placed as in
// the truth.
std::vector<float> NextColdCase(const PoserFixture& f, Poser& poser, int* frame) {
  const Clip& clip = f.clip.clip;
  *frame = (*frame + 7) % clip.frame_count;
  FkJacobian fk(*clip.skeleton);
  const std::vector<float> truth = clip.FrameValues(*frame);
  fk.SetPose(truth);
  poser.SetConstraints(PointConstraints(fk, f.six));
  std::vector<float> current(truth.size(), 0.0f);
  for (int c = 0; c < 6; ++c) current[c] = truth[c];  // the root's channels come first in the walk
  return current;
}

// Six 3D points taken from frames 7 apart, solved from the best component
// mean (the root placed as in the true pose); only the solve is timed.
// Arg: lambda_prior x 100 (0 = plain bounded IK, the baseline in the same run).
void BM_PoserColdSolve(benchmark::State& state) {
  const PoserFixture& f = Fixture();
  const Clip& clip = f.clip.clip;
  Poser poser(clip.skeleton, f.prior);
  PoserOptions options;
  options.weights.prior = static_cast<double>(state.range(0)) / 100.0;
  options.lm.max_iterations = 100;
  int frame = 0;
  double energy = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::vector<float> start = poser.BestComponentMeanStart(NextColdCase(f, poser, &frame), options);
    state.ResumeTiming();
    const PoseSolution solution = poser.Solve(start, options);
    energy += solution.energy;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["energy"] = energy / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PoserColdSolve)->Arg(100)->Arg(0)->Unit(benchmark::kMicrosecond);

// The cold solve as an editor calls it (Poser::SolveCold): the Arg best
// component means as starts, root aligned on the targets, a solve from each,
// the lowest energy kept; choosing the starts is timed too. lambda_prior = 1,
// the library's LM defaults. Arg 1 is the single-start baseline.
void BM_PoserSolveCold(benchmark::State& state) {
  const PoserFixture& f = Fixture();
  Poser poser(f.clip.clip.skeleton, f.prior);
  PoserOptions options;
  options.weights.prior = 1.0;
  const int starts = static_cast<int>(state.range(0));
  int frame = 0;
  double energy = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::vector<float> current = NextColdCase(f, poser, &frame);
    state.ResumeTiming();
    energy += poser.SolveCold(current, options, starts).energy;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["energy"] = energy / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PoserSolveCold)->Arg(1)->Arg(kDefaultColdStarts)->Unit(benchmark::kMicrosecond);


#ifdef WAVANIM_HAVE_CERES
// The Ceres baseline: the poser's energy E = sum_c w_c/2 |r_c|^2 + lambda
// (-ln p) as a least-squares problem for Ceres' Levenberg-Marquardt (dense
// Cholesky, the same bounds, start, iteration cap and relative energy
// tolerance). The mixture is not a sum of squares, so its term is one residual
// r = sqrt(2 lambda (-ln p - c)) with c <= -ln p everywhere (the log of the
// mixture's largest possible density): the same E up to a constant, but the
// Gauss-Newton model of the prior is rank one, which is what a generic
// least-squares solver gets without the frozen-responsibility form.
// The six point constraints (point weight, each constraint's own weight).
class ConstraintCost : public ceres::CostFunction {
 public:
  ConstraintCost(const Skeleton& s, const std::vector<Constraint>& constraints, const PoserWeights& weights)
      : fk_(s), constraints_(constraints), weight_(std::sqrt(weights.point)), values_(s.channel_count()),
        ja_(3, s.channel_count()), jb_(3, s.channel_count()), j_(3, s.channel_count()) {
    int rows = 0;
    for (const Constraint& c : constraints) rows += ResidualCount(c);
    set_num_residuals(rows);
    mutable_parameter_block_sizes()->push_back(s.channel_count());
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const int n = static_cast<int>(values_.size());
    for (int i = 0; i < n; ++i) values_[i] = static_cast<float>(x[0][i]);
    fk_.SetPose(values_);
    int row = 0;
    for (const Constraint& c : constraints_) {
      const int m = ResidualCount(c);
      Eigen::Map<Eigen::VectorXd> r(residuals + row, m);
      EvaluateConstraint(c, fk_, ScreenCamera{}, r, jacobians ? &j_ : nullptr, ja_, jb_);
      r *= weight_ * std::sqrt(c.weight);
      if (jacobians && jacobians[0])
        for (int a = 0; a < m; ++a)
          for (int b = 0; b < n; ++b) jacobians[0][(row + a) * n + b] = weight_ * std::sqrt(c.weight) * j_(a, b);
      row += m;
    }
    return true;
  }

 private:
  mutable FkJacobian fk_;
  std::vector<Constraint> constraints_;
  double weight_;
  mutable std::vector<float> values_;
  mutable Eigen::Matrix<double, 3, Eigen::Dynamic> ja_, jb_;
  mutable Eigen::MatrixXd j_;  // the constraint's Jacobian (3 x n for the point constraints used here)
};

class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(const MfaModel& mfa, const std::vector<int>& pose_channels, int channels, double lambda)
      : mfa_(mfa), pose_channels_(pose_channels), lambda_(lambda), pose_(static_cast<Eigen::Index>(pose_channels.size())),
        gradient_(pose_.size()) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(channels);
    // c = -ln sum_k pi_k max_x N_k(x) = -ln sum_k pi_k (2 pi)^(-r/2) |Sigma_k|^(-1/2)
    double best = -1e300;
    std::vector<double> logs;
    for (int k = 0; k < mfa.component_count(); ++k) {
      logs.push_back(std::log(mfa.components()[k].weight) - 0.5 * pose_.size() * std::log(2.0 * M_PI) - 0.5 * mfa.log_det(k));
      best = std::max(best, logs.back());
    }
    double sum = 0.0;
    for (const double l : logs) sum += std::exp(l - best);
    floor_ = -(best + std::log(sum)) - 1e-6;
  }
  double floor() const { return floor_; }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    for (std::size_t i = 0; i < pose_channels_.size(); ++i) pose_[static_cast<Eigen::Index>(i)] = x[0][pose_channels_[i]];
    const double nld = mfa_.NegLogDensity(pose_, jacobians ? &gradient_ : nullptr, workspace_);
    const double r = std::sqrt(2.0 * lambda_ * std::max(nld - floor_, 1e-12));
    residuals[0] = r;
    if (jacobians && jacobians[0]) {
      const int n = parameter_block_sizes()[0];
      std::fill(jacobians[0], jacobians[0] + n, 0.0);
      for (std::size_t i = 0; i < pose_channels_.size(); ++i) jacobians[0][pose_channels_[i]] = lambda_ * gradient_[static_cast<Eigen::Index>(i)] / r;
    }
    return true;
  }

 private:
  const MfaModel& mfa_;
  std::vector<int> pose_channels_;
  double lambda_, floor_ = 0.0;
  mutable Eigen::VectorXd pose_, gradient_;
  mutable MfaModel::Workspace workspace_;
};

void BM_PoserColdSolveCeres(benchmark::State& state) {
  const PoserFixture& f = Fixture();
  const Clip& clip = f.clip.clip;
  const Skeleton& s = *clip.skeleton;
  Poser poser(clip.skeleton, f.prior);
  PoserOptions options;
  options.weights.prior = 1.0;
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-10;
  if (state.range(0) == 1) solver.gradient_tolerance = solver.parameter_tolerance = 1e-14;  // run to the iteration cap, near enough
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  int frame = 0;
  double energy = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::vector<float> start = poser.BestComponentMeanStart(NextColdCase(f, poser, &frame), options);
    std::vector<double> x(start.begin(), start.end());
    for (int i = 0; i < s.channel_count(); ++i) x[i] = std::clamp(x[i], poser.lower()[i], poser.upper()[i]);
    ceres::Problem problem;
    problem.AddResidualBlock(new ConstraintCost(s, poser.constraints(), options.weights), nullptr, x.data());
    auto* prior = new PriorCost(f.prior->mfa, poser.pose_channels(), s.channel_count(), options.weights.prior);
    problem.AddResidualBlock(prior, nullptr, x.data());
    for (int i = 0; i < s.channel_count(); ++i) {
      if (std::isfinite(poser.lower()[i])) problem.SetParameterLowerBound(x.data(), i, poser.lower()[i]);
      if (std::isfinite(poser.upper()[i])) problem.SetParameterUpperBound(x.data(), i, poser.upper()[i]);
    }
    ceres::Solver::Summary summary;
    state.ResumeTiming();
    ceres::Solve(solver, &problem, &summary);
    state.PauseTiming();
    energy += summary.final_cost + options.weights.prior * prior->floor();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["energy"] = energy / static_cast<double>(state.iterations());
}
// Arg 0: the same relative energy tolerance as ours (Ceres' other tolerances
// at their defaults); 1: every tolerance tight, so it runs until it stalls.
BENCHMARK(BM_PoserColdSolveCeres)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
#endif

// The drag example's step: the left hand moved 1 cm from the last solution,
// warm start, 20 LM iterations at most, stop at a 1e-6 relative gain; the
// drag restarts from the clip's pose every 50 steps.
void BM_PoserDragStep(benchmark::State& state) {
  const PoserFixture& f = Fixture();
  const Clip& clip = f.clip.clip;
  Poser poser(clip.skeleton, f.prior);
  PoserOptions options;
  options.weights.prior = 1.0;
  options.lm.max_iterations = 20;
  options.lm.energy_tolerance = 1e-6;
  FkJacobian fk(*clip.skeleton);
  const std::vector<float> rest = clip.FrameValues(0);
  fk.SetPose(rest);
  std::vector<Constraint> drag = PointConstraints(fk, {f.six[2]});
  const glm::dvec3 start = drag[0].target;
  std::vector<float> pose = rest;
  int step = 0;
  for (auto _ : state) {
    if (step++ % 50 == 0) pose = rest, drag[0].target = start;
    drag[0].target.x += 0.01;
    poser.SetConstraints(drag);
    pose = poser.Solve(pose, options).values;
    benchmark::DoNotOptimize(pose.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoserDragStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wavanim

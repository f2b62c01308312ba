// Poser microbenchmarks (issue: <= 1 ms median and <= 3 ms p99 per cold
// solve, <= 0.3 ms per warm drag step, one core). The built-in walk and an
// MFA trained on it (K = 10, q = 5, the eval-poser defaults); eval-poser
// measures the same solves on held-out CMU subjects.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/ik/poser.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/pose_prior/pose_set.h"
#include "wavanim/pose_prior/prior_asset.h"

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
  FkJacobian fk(*clip.skeleton);
  int frame = 0;
  for (auto _ : state) {
    state.PauseTiming();
    frame = (frame + 7) % clip.frame_count;
    const std::vector<float> truth = clip.FrameValues(frame);
    fk.SetPose(truth);
    poser.SetConstraints(PointConstraints(fk, f.six));
    std::vector<float> current(truth.size(), 0.0f);
    for (int c = 0; c < 6; ++c) current[c] = truth[c];  // the root's channels come first in the walk
    const std::vector<float> start = poser.BestComponentMeanStart(current, options);
    state.ResumeTiming();
    benchmark::DoNotOptimize(poser.Solve(start, options).values.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PoserColdSolve)->Arg(100)->Arg(0)->Unit(benchmark::kMicrosecond);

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

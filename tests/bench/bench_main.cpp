// wavanim-bench: Google Benchmark microbenchmarks (not part of the test
// suite; build with -DWAVANIM_BENCHMARKS=ON, run scripts/bench.sh).
// Every benchmark reports items = frames (or samples) processed.
#include <benchmark/benchmark.h>

#include <vector>

#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/pose_prior/mfa.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/runtime/wavelet.h"

#include <random>
#include <string>

#include "runtime_bench.h"

namespace wavanim {
namespace {

const ImportedClip& Walk(int frames) {
  static std::vector<std::pair<int, ImportedClip>> cache;
  for (auto& [n, clip] : cache)
    if (n == frames) return clip;
  SyntheticWalkOptions options;
  options.frames = frames;
  cache.emplace_back(frames, MakeSyntheticWalk(options));
  return cache.back().second;
}

// One frame: channel values -> local transforms -> model matrices (float, 31 joints).
void BM_LocalPoseAndModel(benchmark::State& state) {
  const Clip& clip = Walk(1200).clip;
  std::vector<Transform> local(clip.skeleton->joints.size());
  std::vector<glm::mat4> model(local.size());
  int frame = 0;
  for (auto _ : state) {
    ClipFrameLocalPose<float>(clip, frame, local);
    LocalToModel<float>(*clip.skeleton, local, model);
    benchmark::DoNotOptimize(model.data());
    frame = (frame + 1) % clip.frame_count;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LocalPoseAndModel);

// The metrics over a whole clip of N frames (two double-precision FK passes per frame).
void BM_MeasureError(benchmark::State& state) {
  const Clip& clip = Walk(static_cast<int>(state.range(0))).clip;
  for (auto _ : state) benchmark::DoNotOptimize(MeasureError(clip, clip).max_joint_error_cm);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_MeasureError)->Arg(5000)->Unit(benchmark::kMillisecond);

void BM_ImportBvh(benchmark::State& state) {
  const std::string text = ExportBvh(Walk(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(ImportBvh(text, "walk.bvh").clip.frame_count);
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ImportBvh)->Arg(5000)->Unit(benchmark::kMillisecond);

// Retargeting a clip of N frames onto another body (the walk's skeleton with
// 1.2 times longer bones and XYZ Euler order): two FK passes and an Euler
// decomposition per joint and frame. Baseline in the same run: MeasureError
// above (two FK passes per frame).
void BM_Retarget(benchmark::State& state) {
  const Clip& clip = Walk(static_cast<int>(state.range(0))).clip;
  auto other = std::make_shared<Skeleton>(*clip.skeleton);
  for (Joint& j : other->joints) {
    j.rest.translation *= 1.2f;
    j.rotation_order = RotationOrder::XYZ;
  }
  other->Finalize();
  const RetargetMap map = FindRetargetMap(*clip.skeleton, *other);
  for (auto _ : state) benchmark::DoNotOptimize(RetargetClip(clip, other, map).samples.data());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Retarget)->Arg(5000)->Unit(benchmark::kMillisecond);

// Forward + inverse lifting transform of one channel of N samples.
void BM_WaveletRoundTrip(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<float> x(n), scratch(n);
  for (int i = 0; i < n; ++i) x[i] = static_cast<float>(i % 17) * 0.1f;
  for (auto _ : state) {
    wavelet::Forward<float>(x, scratch);
    wavelet::Inverse<float>(x, scratch);
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_WaveletRoundTrip)->Arg(2000);

// A synthetic MFA-like pose set: r = 56, N poses from K = 70 random components
// (the paper's sizes; the CMU data here has ~90k poses at 120 Hz, fewer at 30).
const Eigen::MatrixXd& SyntheticPoses(Eigen::Index n) {
  static Eigen::MatrixXd poses;
  if (poses.cols() != n) {
    std::mt19937 rng(9);
    std::normal_distribution<double> g(0.0, 1.0);
    Eigen::MatrixXd centres(56, 70);
    for (Eigen::Index i = 0; i < centres.size(); ++i) centres.data()[i] = g(rng);
    poses.resize(56, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      poses.col(j) = centres.col(j % 70);
      for (int i = 0; i < 56; ++i) poses(i, j) += 0.3 * g(rng);
    }
  }
  return poses;
}

MfaModel SyntheticModel(int r, int K, int q) {
  std::mt19937 rng(10);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<MfaComponent> components;
  for (int k = 0; k < K; ++k) {
    MfaComponent c;
    c.weight = 1.0 + k % 3;
    c.mean = Eigen::VectorXd::NullaryExpr(r, [&] { return g(rng); });
    c.factors = Eigen::MatrixXd::NullaryExpr(r, q, [&] { return 0.3 * g(rng); });
    c.psi = Eigen::VectorXd::Constant(r, 0.05);
    components.push_back(c);
  }
  return MfaModel(components);
}

// One EM iteration (E-step on both cores + M-step), r = 56, K = 70, q = 5.
void BM_EmIteration(benchmark::State& state) {
  const Eigen::MatrixXd& poses = SyntheticPoses(state.range(0));
  const MfaModel model = SyntheticModel(56, 70, 5);
  EmOptions options;
  options.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    EmIteration info;
    benchmark::DoNotOptimize(EmStep(model, poses, options, &info));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EmIteration)->Args({1000000, 2})->Args({1000000, 1})->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// -ln p(x) and its gradient, K = 70, q = 5, r = 56 (the poser's inner loop).
void BM_PriorValueGradient(benchmark::State& state) {
  const MfaModel model = SyntheticModel(56, 70, 5);
  const Eigen::VectorXd x = model.components()[3].mean * 0.9 + model.components()[7].mean * 0.1;
  MfaModel::Workspace workspace;
  Eigen::VectorXd gradient(56);
  for (auto _ : state) benchmark::DoNotOptimize(model.NegLogDensity(x, &gradient, workspace));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PriorValueGradient);

}  // namespace
}  // namespace wavanim

// --data DIR chooses the clips of the runtime benchmarks (runtime_bench.cpp);
// every other argument goes to Google Benchmark.
int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) {
      wavanim::bench::SetDataDir(argv[++i]);
    } else if (a.rfind("--data=", 0) == 0) {
      wavanim::bench::SetDataDir(a.substr(7));
    } else {
      rest.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  wavanim::bench::RegisterRuntimeBenchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

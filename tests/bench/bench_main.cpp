// wavanim-bench: Google Benchmark microbenchmarks (not part of the test
// suite; build with -DWAVANIM_BENCHMARKS=ON, run scripts/bench.sh).
// Every benchmark reports items = frames (or samples) processed.
#include <benchmark/benchmark.h>

#include <vector>

#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/wavelet.h"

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

}  // namespace
}  // namespace wavanim

BENCHMARK_MAIN();

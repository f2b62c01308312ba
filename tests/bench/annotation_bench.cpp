// Root motion, events and sync groups per character and frame, beside the
// pose sample of the same clip (BM_AnnotatedSamplePose, the baseline in the
// same run): the synthetic walk (480 frames, 120 Hz) baked with a planar
// root-motion track and eight sync markers, played forward at 1/60 s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "wavanim/bake/codec/annotated_bake.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/clip_events.h"
#include "wavanim/runtime/root_motion.h"
#include "wavanim/runtime/sampling_job.h"

namespace wavanim {
namespace {

struct AnnotatedWalk {
  ImportedClip source;
  WaveletClipFile file;
  RootMotionTrack track;
  AnnotatedWalk() {
    SyntheticWalkOptions o;
    o.frames = 480;
    source = MakeSyntheticWalk(o);
    AnnotationOptions a;
    a.root_motion = RootMotionMode::kPlanar;
    const double duration = (o.frames - 1) / o.sample_rate;
    for (double t = 0.0; t + 0.5 / o.stride_frequency <= duration; t += 1.0 / o.stride_frequency) {
      a.events.push_back({t, "foot_down_l", ClipEventKind::kSyncMarker});
      a.events.push_back({t + 0.5 / o.stride_frequency, "foot_down_r", ClipEventKind::kSyncMarker});
    }
    BakeSettings s;
    s.value = 0.01;
    const std::string bytes = BakeAnnotatedClip(source.clip, s, a).result.bytes;
    if (!file.Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, "walk").empty()) std::abort();
    if (!track.Bind(file.clip()).empty()) std::abort();
  }
};

const AnnotatedWalk& Walk() {
  static const AnnotatedWalk walk;
  return walk;
}

void BM_AnnotatedSamplePose(benchmark::State& state) {
  const AnnotatedWalk& w = Walk();
  SamplingContext context(w.file.clip());
  std::vector<Transform> pose(static_cast<std::size_t>(w.file.clip().joint_count()));
  SamplingJob job;
  job.clip = &w.file.clip();
  job.skeleton = w.source.clip.skeleton.get();
  job.loop = true;
  job.context = &context;
  job.output = pose;
  float t = 0.0f;
  for (auto _ : state) {
    job.time = t += 1.0f / 60.0f;
    job.Run();
    benchmark::DoNotOptimize(pose.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AnnotatedSamplePose);

void BM_RootMotionDelta(benchmark::State& state) {
  const AnnotatedWalk& w = Walk();
  SamplingContext context(w.track.clip());
  Transform delta;
  RootMotionJob job{&w.track, 0.0f, 0.0f, true, &context, &delta};
  float t = 0.0f;
  for (auto _ : state) {
    job.from = t;
    job.to = t += 1.0f / 60.0f;
    job.Run();
    benchmark::DoNotOptimize(delta);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RootMotionDelta);

void BM_EventsCrossed(benchmark::State& state) {
  const AnnotatedWalk& w = Walk();
  ClipEvent out[8];
  float t = 0.0f;
  int crossed = 0;
  for (auto _ : state) {
    crossed += EventsCrossed(w.file.clip(), t, t + 1.0f / 60.0f, true, out);
    t += 1.0f / 60.0f;
  }
  benchmark::DoNotOptimize(crossed);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EventsCrossed);

void BM_SyncedTime(benchmark::State& state) {
  const AnnotatedWalk& w = Walk();
  const WaveletClip& clip = w.file.clip();
  float leader = 0.0f, follower = 0.0f;
  for (auto _ : state) {
    leader = std::fmod(leader + 1.0f / 60.0f, clip.duration());
    follower = SyncedTime(clip, leader, clip, follower);
    benchmark::DoNotOptimize(follower);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SyncedTime);

}  // namespace
}  // namespace wavanim

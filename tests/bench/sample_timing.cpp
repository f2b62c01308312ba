// wavanim-sample-timing: times SamplingJob::Run on one .wclip, for A/B runs
// of two builds (docs/benchmarks.md#runtime: the per-change rows).
//
//   wavanim-sample-timing CLIP.wclip [CALLS] [--planes]
//
// Prints, in ns per call: forward playback at 60 Hz, random times (1 024
// uniform), the median of 2 000 clip-flushed cold seeks at 100 evenly spaced
// times (ACL's protocol, as BM_SamplePoseColdClip), and the random / forward
// ratio measured as 40 alternating bursts of 2 000 calls of each (the median
// of the per-round ratios cancels the VM's drift between minutes).
// Then the clip's form, its bytes in memory and the context's. The clip
// must embed its skeleton (not baked with --strip-skeleton); a compact file
// is expanded as WaveletClipFile does (0 levels: resident).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "clip_flush.h"
#include "wavanim/runtime/clip_base_pose.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace {

using Clock = std::chrono::steady_clock;

double Nanoseconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::nano>(b - a).count(); }

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wavanim;
  // --planes: a compact file expands into the coefficient planes (the baseline), not the resident form.
  const bool planes = argc >= 2 && std::string(argv[argc - 1]) == "--planes";
  if (planes) --argc;
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: wavanim-sample-timing CLIP.wclip [CALLS (default 20000)] [--planes]\n");
    return 2;
  }
  const int calls = argc == 3 ? std::max(1, std::atoi(argv[2])) : 20000;
  WaveletClipFile file;
  if (std::string e = file.Open(argv[1], planes ? WaveletClipFile::Expansion::kPacked : WaveletClipFile::Expansion::kResident); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    return 1;
  }
  const WaveletClip& clip = file.clip();
  Skeleton skeleton;
  if (std::string e = ReadEmbeddedSkeleton(clip, &skeleton); !e.empty()) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.c_str());
    return 1;
  }
  ClipBasePose base;
  if (std::string e = base.Build(clip, skeleton); !e.empty()) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.c_str());
    return 1;
  }
  SamplingContext context(clip);
  std::vector<Transform> out(static_cast<std::size_t>(skeleton.joint_count()));
  SamplingJob job;
  job.clip = &clip;
  job.skeleton = &skeleton;
  job.base_pose = &base;
  job.context = &context;
  job.output = out;

  const float duration = clip.duration();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(0.0f, duration);
  std::vector<float> random_times(1024);
  for (float& t : random_times) t = uniform(rng);
  float forward_time = 0.0f;
  std::size_t next_random = 0;
  auto forward = [&](int n) {
    for (int i = 0; i < n; ++i) {
      job.time = forward_time;
      job.Run();
      forward_time += 1.0f / 60.0f;
      if (forward_time > duration) forward_time = 0.0f;
    }
  };
  auto random = [&](int n) {
    for (int i = 0; i < n; ++i) {
      job.time = random_times[next_random++ & 1023];
      job.Run();
    }
  };

  auto a = Clock::now();
  forward(calls);
  auto b = Clock::now();
  random(calls);
  auto c = Clock::now();
  const double forward_ns = Nanoseconds(a, b) / calls, random_ns = Nanoseconds(b, c) / calls;

  std::vector<double> cold;
  for (int i = 0; i < 2000; ++i) {
    bench::FlushClip(clip, base);  // a no-op off x86-64: the cold figure is then a warm seek
    context.Invalidate();
    job.time = duration * static_cast<float>(i % 100) / 99.0f;
    const auto start = Clock::now();
    job.Run();
    cold.push_back(Nanoseconds(start, Clock::now()));
  }

  std::vector<double> ratio;
  for (int round = 0; round < 40; ++round) {
    const auto t0 = Clock::now();
    forward(2000);
    const auto t1 = Clock::now();
    random(2000);
    const auto t2 = Clock::now();
    ratio.push_back(Nanoseconds(t1, t2) / Nanoseconds(t0, t1));
  }
  std::printf("%s: forward %.0f ns, random %.0f ns, cold (clip flushed, median) %.0f ns, random / forward %.2f (median of 40 rounds); "
              "%s, %zu bytes in memory, context %zu bytes\n",
              argv[1], forward_ns, random_ns, Median(cold), Median(ratio), clip.resident() ? "resident" : "packed", clip.size_bytes(), context.size_bytes());
  return 0;
}

#include "wavanim/bake/wclip_sampler.h"

#include <chrono>
#include <cstdint>

#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

void WclipSampler::Load(std::span<const std::byte> bytes, const std::string& name, const Skeleton* skeleton) {
  if (std::string e = file_.Assign(bytes, name); !e.empty()) throw ImportError(name, "", e);
  if (skeleton) {
    skeleton_ = *skeleton;
  } else if (std::string e = ReadEmbeddedSkeleton(file_.clip(), &skeleton_); !e.empty()) {
    throw ImportError(name, "", e + " (baked with --strip-skeleton: give the skeleton's clip)");
  }
  if (std::string e = base_.Build(file_.clip(), skeleton_); !e.empty()) throw ImportError(name, "", e);
  context_.Reserve(file_.clip());
  local_.assign(static_cast<std::size_t>(skeleton_.joint_count()), Transform{});
  model_ = local_;
}

void WclipSampler::LoadFile(const std::string& path, const Skeleton* skeleton) {
  const std::string bytes = ReadFileBytes(path, WaveletClipFile::kDefaultMaxFileBytes);
  Load({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, path, skeleton);
}

void WclipSampler::SampleLocal(float time, bool loop, int level_of_detail, std::span<Transform> out) {
  SamplingJob job;
  job.clip = &file_.clip();
  job.skeleton = &skeleton_;
  job.base_pose = &base_;
  job.time = time;
  job.loop = loop;
  job.level_of_detail = level_of_detail;
  job.context = &context_;
  job.output = out;
  if (!job.Run()) throw Error("WclipSampler: the sampling job refused its inputs (time " + std::to_string(time) + ")");
}

void WclipSampler::SamplePositions(float time, bool loop, int level_of_detail, std::span<float> xyz) {
  SampleLocal(time, loop, level_of_detail, local_);
  LocalToModelTransforms<float>(skeleton_, local_, model_);
  for (std::size_t j = 0; j < model_.size() && 3 * j + 2 < xyz.size(); ++j)
    for (int a = 0; a < 3; ++a) xyz[3 * j + static_cast<std::size_t>(a)] = model_[j].translation[a];
}

WclipSampler::SamplingCost WclipSampler::MeasureSamplingCost(int calls) {
  using Clock = std::chrono::steady_clock;
  const float duration = clip().duration();
  float sink = 0.0f;  // keeps the samples observable
  auto run = [&](auto time_of) {
    SampleLocal(time_of(0), true, 0, local_);  // warm the context and caches
    const auto start = Clock::now();
    for (int i = 0; i < calls; ++i) {
      SampleLocal(time_of(i), true, 0, local_);
      sink += local_[0].translation.x;
    }
    return std::chrono::duration<double, std::nano>(Clock::now() - start).count() / calls;
  };
  SamplingCost cost;
  cost.forward_ns = run([](int i) { return static_cast<float>(i) / 60.0f; });
  std::uint32_t state = 12345;  // a fixed linear congruential sequence: the same times on every build
  cost.random_ns = run([&](int) {
    state = state * 1664525u + 1013904223u;
    return duration * static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
  });
  observed_ = sink;  // the samples are used: the loops cannot be removed
  return cost;
}

}  // namespace wavanim

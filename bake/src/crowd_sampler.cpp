#include "wavanim/bake/crowd_sampler.h"

#include <algorithm>
#include <chrono>

#include "wavanim/base/error.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

CrowdSampler::Cost CrowdSampler::Run(const WclipSampler& sampler, int count, double time, int level_of_detail) {
  using Clock = std::chrono::steady_clock;
  const WaveletClip& clip = sampler.clip();
  const Skeleton& s = sampler.skeleton();
  const std::size_t n = static_cast<std::size_t>(s.joint_count());
  const std::size_t characters = static_cast<std::size_t>(std::max(0, count));
  if (clip_ != &clip || content_id_ != clip.content_id()) {
    if (std::string why = base_.Build(clip, s); !why.empty()) throw Error(why);
    contexts_.clear();
    clip_ = &clip;
    content_id_ = clip.content_id();
  }
  if (contexts_.size() != characters) {
    contexts_.resize(characters);
    for (SamplingContext& c : contexts_) c.Reserve(clip);
  }
  local_.resize(n * characters);
  model_.resize(n);
  positions_.resize(3 * n * characters);
  const int level = std::clamp(level_of_detail, 0, clip.detail_levels());
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < characters; ++i) {
    SamplingJob job;
    job.clip = &clip;
    job.skeleton = &s;
    job.base_pose = &base_;
    job.time = static_cast<float>(time + 0.6180339887 * static_cast<double>(i));  // golden-ratio phases: no two characters in step
    job.loop = true;
    job.level_of_detail = level;
    job.context = &contexts_[i];
    job.output = std::span<Transform>(local_.data() + n * i, n);
    if (!job.Run()) throw Error("the sampling job refused its inputs");
  }
  const auto t1 = Clock::now();
  for (std::size_t i = 0; i < characters; ++i) {
    LocalToModelTransforms<float>(s, std::span<const Transform>(local_.data() + n * i, n), model_);
    float* out = positions_.data() + 3 * n * i;
    for (std::size_t j = 0; j < n; ++j)
      for (int k = 0; k < 3; ++k) out[3 * j + static_cast<std::size_t>(k)] = model_[j].translation[k];
  }
  const auto t2 = Clock::now();
  return {std::chrono::duration<double, std::milli>(t1 - t0).count(), std::chrono::duration<double, std::milli>(t2 - t1).count()};
}

}  // namespace wavanim

#include "wavanim/runtime/root_motion.h"

#include <cmath>

namespace wavanim {

std::string RootMotionTrack::Bind(const WaveletClip& clip) {
  clip_ = WaveletClip();
  const std::span<const std::byte> bytes = clip.annotations().root_motion_clip();
  if (bytes.empty()) return "the clip has no root-motion track (bake it with --root-motion)";
  WaveletClip track;
  if (std::string e = WaveletClip::Load(bytes, &track); !e.empty()) return "root-motion track: " + e;
  if (std::string e = ReadEmbeddedSkeleton(track, &skeleton_); !e.empty()) return "root-motion track: " + e;
  clip_ = track;
  SamplingContext context(clip_);
  start_ = Sample(0.0f, &context);
  cycle_ = Compose(InverseRigid(start_), Sample(clip_.duration(), &context));
  return {};
}

Transform RootMotionTrack::Sample(float time, SamplingContext* context) const {
  Transform out;
  SamplingJob job;
  job.clip = &clip_;
  job.skeleton = &skeleton_;
  job.time = time;
  job.context = context;
  job.output = {&out, 1};
  job.Run();
  out.scale = glm::vec3(1.0f);
  return out;
}

Transform InverseRigid(const Transform& x) {
  Transform inverse;
  inverse.rotation = glm::conjugate(x.rotation);
  inverse.translation = -(inverse.rotation * x.translation);
  return inverse;
}

namespace {

// x^k for a rigid transform, by squaring (k may be negative).
Transform Power(Transform x, long long k) {
  if (k < 0) {
    x = InverseRigid(x);
    k = -k;
  }
  Transform result;
  while (k > 0) {
    if (k & 1) result = Compose(result, x);
    x = Compose(x, x);
    k >>= 1;
  }
  return result;
}

}  // namespace

bool RootMotionJob::Validate() const {
  return track != nullptr && track->bound() && context != nullptr && context->Fits(track->clip()) && output != nullptr &&
         std::isfinite(from) && std::isfinite(to);
}

bool RootMotionJob::Run() const {
  if (!Validate()) return false;
  const float duration = track->duration();
  if (!loop || duration <= 0.0f) {
    const auto clamp = [duration](float t) { return std::fmin(std::fmax(t, 0.0f), duration); };
    *output = Compose(InverseRigid(track->Sample(clamp(from), context)), track->Sample(clamp(to), context));
    return true;
  }
  // Unwrapped, the track is M_u(t) = M(0) C^k M(0)^-1 M(t - kD) on the k-th
  // pass, with C = M(0)^-1 M(D) the move of one cycle.
  const double d = duration;
  const double pass_from = std::floor(from / d), pass_to = std::floor(to / d);
  const auto local = [d](double t, double pass) { return static_cast<float>(std::fmin(std::fmax(t - pass * d, 0.0), d)); };
  const Transform& start = track->start();
  const Transform& cycle = track->cycle();
  const Transform at_from = track->Sample(local(from, pass_from), context);
  const Transform at_to = track->Sample(local(to, pass_to), context);
  const Transform passes = Compose(Compose(start, Power(cycle, static_cast<long long>(pass_to - pass_from))), InverseRigid(start));
  *output = Compose(Compose(InverseRigid(at_from), passes), at_to);
  output->rotation = glm::normalize(output->rotation);
  return true;
}

Transform BlendRootMotion(std::span<const Transform> deltas, std::span<const float> weights) {
  Transform out;
  const std::size_t n = std::min(deltas.size(), weights.size());
  float total = 0.0f;
  for (std::size_t i = 0; i < n; ++i) total += std::fmax(weights[i], 0.0f);
  if (!(total > 0.0f)) return out;
  glm::vec3 translation(0.0f);
  glm::quat sum(0.0f, 0.0f, 0.0f, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const float w = std::fmax(weights[i], 0.0f) / total;
    translation += w * deltas[i].translation;
    const glm::quat q = glm::dot(deltas[i].rotation, deltas[0].rotation) < 0.0f ? -deltas[i].rotation : deltas[i].rotation;
    sum = glm::quat(sum.w + w * q.w, sum.x + w * q.x, sum.y + w * q.y, sum.z + w * q.z);
  }
  out.translation = translation;
  out.rotation = glm::length(sum) > 0.0f ? glm::normalize(sum) : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return out;
}

}  // namespace wavanim

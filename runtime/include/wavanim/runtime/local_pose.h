// Channel values -> local joint transforms, following the rules in skeleton.h.
#pragma once

#include <cstddef>
#include <span>

#include "wavanim/runtime/clip.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"

namespace wavanim {

// `values[c * stride]` is the value of channel c. The local transform of joint j:
template <typename T>
TransformT<T> ComputeJointLocal(const Skeleton& skeleton, int j, const float* values, std::size_t stride);

// Every joint's; `out` has one entry per joint.
template <typename T>
void ComputeLocalPose(const Skeleton& skeleton, const float* values, std::size_t stride,
                      std::span<TransformT<T>> out);

// The local pose of frame `frame` (0 <= frame < clip.frame_count) of a clip.
template <typename T>
void ClipFrameLocalPose(const Clip& clip, int frame, std::span<TransformT<T>> out) {
  ComputeLocalPose<T>(*clip.skeleton, clip.samples.data() + frame, static_cast<std::size_t>(clip.frame_count), out);
}

}  // namespace wavanim

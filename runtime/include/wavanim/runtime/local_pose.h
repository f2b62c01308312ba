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

// The rest pose as local transforms: each joint at its rest translation and
// scale; a joint with Euler channels at all angles 0 (pre * post: identity
// for BVH, the ASF axis frame C C^-1), any other at its rest rotation (a glTF
// bind pose). `out` has one entry per joint.
template <typename T>
void RestLocalPose(const Skeleton& skeleton, std::span<TransformT<T>> out) {
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joints[j];
    out[j].translation = glm::vec<3, T>(joint.rest.translation);
    out[j].scale = glm::vec<3, T>(joint.rest.scale);
    out[j].rotation = skeleton.HasEulerRotation(j) ? glm::qua<T>(joint.pre_rotation) * glm::qua<T>(joint.post_rotation) : glm::qua<T>(joint.rest.rotation);
  }
}

// The local pose of frame `frame` (0 <= frame < clip.frame_count) of a clip.
template <typename T>
void ClipFrameLocalPose(const Clip& clip, int frame, std::span<TransformT<T>> out) {
  ComputeLocalPose<T>(*clip.skeleton, clip.frame_samples(frame), static_cast<std::size_t>(clip.frame_count), out);
}

}  // namespace wavanim

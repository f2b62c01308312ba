// Decoded clip signals -> local joint transforms (docs/runtime.md#signals).
//
// Per joint, starting from the rest transform:
//   translation / scale components are replaced by their signals;
//   rotation = rest                              (RotationSource::kRest)
//            | pre * EulerToQuat(order, e) * post (kEuler; absent angles are 0)
//            | exp(v) = (cos |v|/2, sin |v|/2 v/|v|) (kRotationVector)
#pragma once

#include <cstdint>
#include <span>

#include <glm/gtc/quaternion.hpp>

#include "wavanim/runtime/clip_base_pose.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

// The rotation of a rotation vector (axis * angle, radians).
glm::quat RotationVectorToQuat(const glm::vec3& v);
// Its inverse, with the angle in [0, pi] (the caller makes sequences continuous).
glm::vec3 QuatToRotationVector(const glm::quat& q);

// The nine conversion slots of joint j — translation x, y, z; the rotation
// signals (Euler angles or a rotation vector); scale x, y, z — from the rest
// transform and the joint's signals, an animated signal a read as
// values0[p] + alpha (values1[p] - values0[p]), p = clip.value_positions()[a]
// (the sampler's value order), and a constant the same way
// from the constant table (so c + 0: the same bits either way). The slot of
// each signal kind is SlotOfSignalKind(kind).
void GatherJointSlots(const WaveletClip& clip, const Skeleton& skeleton, int j, const float* values0, const float* values1, float alpha,
                      float* slot);
int SlotOfSignalKind(int signal_kind);

// values0[p] (and values1[p] when not null, blended with weight alpha) is the
// value of the animated signal at value position p (clip.value_positions():
// the sampler's value order); constant signals come from the
// clip's constant table. Joints where `mask` is zero are skipped. With `base`
// (built for this clip and skeleton: base->Fits(clip)) the joints without
// animated signals are copied from it and only the others are converted;
// without, every joint is converted (the same result).
void SignalsToLocalPose(const WaveletClip& clip, const Skeleton& skeleton, const ClipBasePose* base, const float* values0,
                        const float* values1, float alpha, std::span<const std::uint8_t> mask, std::span<Transform> output);

}  // namespace wavanim

// Analytic two-bone IK (docs/runtime.md#foot-correction): rotates the hip and
// knee of a hip -> knee -> foot chain so that the foot reaches a target,
// keeping the knee's bend plane from the input pose. No iteration.
//
//   1. bend: rotate the knee about n = (c - a) x (b - a) (the plane's normal)
//      until |c' - a| = clamp(|t - a|, |l1 - l2| + e, l1 + l2 - e), l1 = |b - a|,
//      l2 = |c - b| (law of cosines gives the knee angle);
//   2. swing: rotate the hip by the shortest arc taking c' - a onto t - a.
// a, b, c are the model-space hip, knee and foot positions. Rigid joints
// assumed (no scale on the chain).
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "wavanim/runtime/transform.h"

namespace wavanim {

// `parent` is the model-space transform of the hip's parent (rotation and
// translation). hip, knee, foot are local transforms; hip and knee rotations
// are updated.
template <typename T>
void TwoBoneIk(const TransformT<T>& parent, TransformT<T>* hip, TransformT<T>* knee, const TransformT<T>& foot,
               const glm::vec<3, T>& target);

}  // namespace wavanim

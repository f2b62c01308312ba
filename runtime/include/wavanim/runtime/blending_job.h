// Limb-separable blending of local poses (docs/runtime.md#blending).
//
// Three kinds of layer, applied in this order per joint j:
//  1. normalised layers: w_lj = weight_l * mask_lj (mask = per-joint weights,
//     1 when absent); the result is sum_l w_lj x_l / sum_l w_lj, rotations
//     summed as 4-vectors after flipping each into the first layer's
//     hemisphere, then normalised (nlerp). When sum_l w_lj is below
//     `threshold` the rest pose fills in with weight threshold - sum.
//  2. override layers, in order: x = mix(x, layer, weight * mask_j) — an
//     upper-body overlay needs no inverse mask on the base.
//  3. additive layers, in order: deltas (MakeAdditiveDelta) applied with
//     weight * mask_j: rotation x.r * nlerp(1, d.r, w), translation x.t + w d.t,
//     scale x.s * mix(1, d.s, w).
// No allocation; inputs are spans the caller owns.
#pragma once

#include <span>

#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"

namespace wavanim {

struct BlendLayer {
  std::span<const Transform> pose;         // one per joint
  float weight = 1.0f;
  std::span<const float> joint_weights;    // optional, one per joint
};

struct BlendingJob {
  std::span<const BlendLayer> layers;           // normalised
  std::span<const BlendLayer> override_layers;
  std::span<const BlendLayer> additive_layers;
  std::span<const Transform> rest_pose;         // one per joint
  float threshold = 0.1f;
  std::span<Transform> output;                  // one per joint

  bool Validate() const;
  bool Run() const;
};

// delta such that applying it with weight 1 to `reference` gives `pose`:
// rotation reference.r^-1 * pose.r, translation pose.t - reference.t,
// scale pose.s / reference.s (per joint).
void MakeAdditiveDelta(std::span<const Transform> pose, std::span<const Transform> reference, std::span<Transform> delta);

// The rest pose of a skeleton (each joint's rest transform).
void RestPose(const Skeleton& skeleton, std::span<Transform> out);

}  // namespace wavanim

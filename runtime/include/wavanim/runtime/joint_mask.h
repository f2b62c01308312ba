// Per-joint weights and sampling masks from joint names and subtrees, for
// limb-separable blending ("Spine and below", "LeftUpLeg subtree").
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "wavanim/runtime/skeleton.h"

namespace wavanim {

// Whether `joint` is `root` or below it.
bool IsInSubtree(const Skeleton& skeleton, int joint, int root);

// Sets weights[j] = value for the joint named `root` and every joint below it.
// Returns false (and changes nothing) when no joint has that name.
bool SetSubtreeWeight(const Skeleton& skeleton, std::string_view root, float value, std::span<float> weights);

// mask[j] = 1 where any of the weight sets is non-zero for joint j (an empty
// set counts as all ones): the joints a blend needs sampled.
void SamplingMaskFromWeights(std::span<const std::span<const float>> weight_sets, std::span<std::uint8_t> mask);

}  // namespace wavanim

#include "wavanim/runtime/joint_mask.h"

namespace wavanim {

bool IsInSubtree(const Skeleton& skeleton, int joint, int root) {
  for (int j = joint; j >= 0; j = skeleton.joints[j].parent)
    if (j == root) return true;
  return false;
}

bool SetSubtreeWeight(const Skeleton& skeleton, std::string_view root, float value, std::span<float> weights) {
  const int r = skeleton.FindJoint(root);
  if (r < 0) return false;
  for (int j = r; j < skeleton.joint_count(); ++j)
    if (IsInSubtree(skeleton, j, r)) weights[j] = value;
  return true;
}

void SamplingMaskFromWeights(std::span<const std::span<const float>> weight_sets, std::span<std::uint8_t> mask) {
  for (std::size_t j = 0; j < mask.size(); ++j) {
    bool needed = false;
    for (const auto& w : weight_sets) needed = needed || w.empty() || w[j] != 0.0f;
    mask[j] = needed ? 1 : 0;
  }
}

}  // namespace wavanim

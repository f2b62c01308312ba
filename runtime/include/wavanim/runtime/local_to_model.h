// Forward kinematics: local joint transforms -> model-space matrices.
// Joints are in depth-first order, so one pass from the first joint down
// suffices: model[j] = model[parent(j)] * local[j] (model[root] = local[root]).
#pragma once

#include <span>

#include <glm/glm.hpp>

#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"

namespace wavanim {

template <typename T>
void LocalToModel(const Skeleton& skeleton, std::span<const TransformT<T>> local, std::span<glm::mat<4, 4, T>> model) {
  const int n = skeleton.joint_count();
  for (int j = 0; j < n; ++j) {
    const glm::mat<4, 4, T> m = ToMatrix(local[j]);
    const int p = skeleton.joints[j].parent;
    model[j] = p < 0 ? m : model[p] * m;
  }
}

// The same pass composing transforms instead of matrices (transform.h
// Compose: exact for rigid chains), for offline tools that need model-space
// rotations as quaternions (mirroring, retargeting).
template <typename T>
void LocalToModelTransforms(const Skeleton& skeleton, std::span<const TransformT<T>> local, std::span<TransformT<T>> model) {
  const int n = skeleton.joint_count();
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.joints[j].parent;
    model[j] = p < 0 ? local[j] : Compose(model[p], local[j]);
  }
}

// Partial update after editing local[from] (e.g. IK): recomputes `from` and
// the joints below it, which in depth-first order are the contiguous range
// after it whose parents lie inside the range. model[] above must be current.
template <typename T>
void LocalToModelFrom(const Skeleton& skeleton, int from, std::span<const TransformT<T>> local, std::span<glm::mat<4, 4, T>> model) {
  const int n = skeleton.joint_count();
  for (int j = from; j < n; ++j) {
    const int p = skeleton.joints[j].parent;
    if (j > from && p < from) break;  // left the subtree
    const glm::mat<4, 4, T> m = ToMatrix(local[j]);
    model[j] = p < 0 ? m : model[p] * m;
  }
}

// Model-space position of a joint from its matrix.
template <typename T>
glm::vec<3, T> Position(const glm::mat<4, 4, T>& m) {
  return glm::vec<3, T>(m[3]);
}

// Skinning matrices of a glTF skin: out[i] = model[skin_joints[i]] * inverse_bind[i].
inline void SkinningMatrices(std::span<const glm::mat4> model, std::span<const int> skin_joints,
                             std::span<const glm::mat4> inverse_bind, std::span<glm::mat4> out) {
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = model[skin_joints[i]] * inverse_bind[i];
}

}  // namespace wavanim

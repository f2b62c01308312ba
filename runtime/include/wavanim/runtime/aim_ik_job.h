// Aim / look-at IK (docs/runtime.md#aim-ik): turns a chain of joints — a
// head, its neck, the spine below — so that a ray fixed to the chain's first
// joint (an eye line: its origin and direction in that joint's frame) points
// at a model-space target, each joint taking its share. The joints are
// processed from the first (the head) down; each rotates by the shortest arc
// that would aim the ray from its own position, scaled by its weight and
// clamped to its limit, in its parent's frame, and its subtree's model
// matrices are updated before the next joint aims. A last joint of weight 1
// completes the aim, repeating its step while its limit allows (a few steps:
// the ray's origin swings with it; a target nearer the joint than a few times
// the ray origin's distance from it may need more than the steps it takes). Rigid joints assumed (no scale on the
// chain); the twist about the ray is the shortest arc's. Allocation-free; the
// job keeps no state.
#pragma once

#include <span>

#include <glm/glm.hpp>

#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"

namespace wavanim {

struct AimIkJob {
  const Skeleton* skeleton = nullptr;
  // From the ray's joint down, each joint an ancestor of the one before it
  // (not necessarily its parent): e.g. Head, Neck, Spine1.
  std::span<const int> chain;
  // Per chain joint, in [0, 1]: the share of the remaining aim it takes.
  std::span<const float> weights;
  // Optional, per chain joint: the largest rotation it may take (radians, >= 0).
  std::span<const float> max_angles;
  glm::vec3 target{0.0f};                 // model space
  glm::vec3 forward{0.0f, 0.0f, 1.0f};    // the ray's direction in chain[0]'s frame (non-zero)
  glm::vec3 offset{0.0f};                 // the ray's origin in chain[0]'s frame (the eyes)
  // In: the pose, and its model matrices (LocalToModel of it). Out: the
  // chain's local rotations turned, the model matrices of their subtrees
  // updated; every other joint unchanged.
  std::span<Transform> local;
  std::span<glm::mat4> model;

  bool Validate() const;
  // Returns false (and does nothing) when Validate() fails.
  bool Run() const;
};

}  // namespace wavanim

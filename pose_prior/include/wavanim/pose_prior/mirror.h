// Left/right mirror images of clips, to augment a pose prior's training set
// (docs/pose_prior.md#mirror). A mocap set holds many poses done with one
// side only (a kick with the right leg, a wave with the left hand); a new
// subject does them with the other. The mirror image of every training clip
// is a valid clip of the same skeleton, with the sides swapped.
//
// Joints pair by name (a leading l/r, L/R, left/right, Left/Right or a
// trailing _l/_r, _L/_R, .l/.r, .L/.R): lfemur <-> rfemur, LeftArm <->
// RightArm; joints without a partner are their own mirror. The plane passes
// through the root's rest position, with the normal the mean of the pairs'
// rest offsets (left minus right). With the reflection M(p) = p - 2((p - c).a) a,
// a joint's mirrored model-space transform is
//
//   p'_j' = M(p_j),    R'_j' = S R_j S    (S = I - 2 a a^T)
//
// which, for a unit quaternion (w, v), is (w, -S v). Local rotations follow
// from the parents' (L' = R'_parent^-1 R'_j), Euler channels from
// Pre^-1 L' Post^-1 in the partner's rotation order (nearest to the previous
// frame, so signals stay continuous), translation channels from the local
// offsets.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "wavanim/runtime/clip.h"

namespace wavanim {

struct SkeletonMirror {
  std::vector<int> partner;   // per joint: its mirror joint (itself on the mid-plane)
  glm::dvec3 centre{0.0};     // a point of the plane (the root's rest position)
  glm::dvec3 normal{1.0, 0.0, 0.0};  // unit normal of the plane (model space)
};

// Throws wavanim::Error saying why when the skeleton has no left/right pairs,
// when a pair's parents are not partners, when it has quaternion or scale
// channels, or when its rest pose is not its own mirror image (a joint more
// than `tolerance` times the skeleton's largest bone length from its
// partner's mirrored rest position, or rest rotations that do not mirror).
SkeletonMirror FindSkeletonMirror(const Skeleton& skeleton, double tolerance = 0.1);

// The mirror image of `clip` (same skeleton, rate and frame count).
Clip MirrorClip(const Clip& clip, const SkeletonMirror& mirror);

}  // namespace wavanim

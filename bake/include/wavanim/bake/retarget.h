// Retargeting: a clip of one skeleton played on another with the same kind of
// body (docs/retarget.md). The use here is training a pose prior for one
// skeleton layout on motion captured or converted for another (the CMU
// Daz-friendly BVH onto the CMU ASF bones), and moving clips between the
// naming conventions of the importers (ASF, Motionbuilder BVH, Daz/Poser BVH).
//
// Joints correspond by their role in a humanoid (hips, lower spine, chest,
// left thigh, ...), found from their names; a target joint with no source
// keeps its rest rotation relative to its parent. Each mapped joint copies
// its source's change of model-space rotation since the reference pose,
// expressed in the target's facing frame:
//
//   D_s(t)   = R_s(t) R_s(ref)^-1                       (source, model space)
//   R*_d(t)  = G D_s(t) G^-1 R_d(rest)                  (wanted target rotation)
//   L_d(t)   = R_d,parent(t)^-1 R*_d(t)                 (its local rotation)
//
// where G turns the source's rest frame (up, left) into the target's. The
// local rotation is written into the target joint's channels; a joint
// with fewer than three (a 1-DOF knee) keeps the nearest angles it has and its
// children are solved against the rotation it really took, so a missing DOF
// does not pull the rest of the chain. The root moves by the source root's
// displacement, scaled by the ratio of the two skeletons' hip heights.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wavanim/runtime/clip.h"

namespace wavanim {

struct RetargetMap {
  std::vector<int> source_of;  // per target joint: the source joint it follows, or -1
  int mapped = 0;              // how many target joints follow a source joint
  // The naming convention each skeleton was read in ("cmu-asf",
  // "motionbuilder", "daz", "mixamo"): the one naming most of its joints.
  std::string source_convention, target_convention;
};

// Pairs the joints of `target` with those of `source` by humanoid role (the
// names of CMU ASF, Motionbuilder BVH, Daz/Poser BVH and Mixamo skeletons,
// case-insensitive, with any "namespace:" prefix dropped), or else by equal
// names; then `pairs` (target joint, source joint; an empty source: follow
// nothing) override it. Throws wavanim::Error naming a joint of `pairs` that
// does not exist, or when the hips, both thighs or both upper arms find no
// partner (a role that one skeleton's names do not give is taken from the
// other's through the pairs).
RetargetMap FindRetargetMap(const Skeleton& source, const Skeleton& target, const std::vector<std::pair<std::string, std::string>>& pairs = {});

// Per target joint: whether a retargeted clip measures its rotation. Not a
// joint that follows no source (it keeps its rest rotation), nor one that
// follows the same source joint as an ancestor (a chain of two target joints
// on one source bone, ASF lowerneck and upperneck on a BVH Neck: the first
// takes the whole rotation, the second stays at rest). A pose prior
// marginalises the DOFs of the others (docs/pose_prior.md#unmeasured-dofs).
std::vector<bool> MeasuredJoints(const RetargetMap& map, const Skeleton& target);

// The limbs a humanoid's naming conventions (above) identify, for tools that
// place things on bones by role (synthesis/ mounts its virtual sensors so).
enum class HumanoidBone { kHips, kHead, kUpperArm, kForeArm, kHand, kThigh, kShin, kFoot };
// The joint of `bone` on the left (0) and right (1) side, or -1 where the
// skeleton's names do not give it (for kHips and kHead both entries agree).
std::array<int, 2> FindHumanoidBone(const Skeleton& skeleton, HumanoidBone bone);

// The source frame a retarget takes as its reference pose when none is
// given: -1 (the rest pose) when the source's rest pose stands upright (spine
// up, legs down, the arms' left the legs' left, each within about 30
// degrees), else the frame that stands most nearly so. Exports whose zero
// rotations are not a pose (ACCAD's MotionBuilder BVH: the chest along +X,
// the arms' left opposite the legs') need a frame of the motion.
int ChooseReferenceFrame(const Clip& source);

struct RetargetOptions {
  static constexpr int kAutomatic = -1;  // ChooseReferenceFrame
  static constexpr int kRestPose = -2;   // the source skeleton's rest pose, standing or not
  // The source frame whose pose matches the target's rest pose (for the CMU
  // Daz and Motionbuilder BVH: their T-pose, frame 0, equals their rest pose),
  // or kAutomatic or kRestPose.
  int reference_frame = kAutomatic;
};

// The source clip on `target`, frame for frame at the source's rate. Euler
// channels get the nearest angles (continuous from frame to frame),
// quaternion channels the local rotation itself; scale channels and the
// translation channels of joints other than the hips keep the rest values.
// Throws wavanim::Error when `map` does not fit the two skeletons or for a
// bad reference frame.
Clip RetargetClip(const Clip& source, std::shared_ptr<const Skeleton> target, const RetargetMap& map, const RetargetOptions& options = {});

}  // namespace wavanim

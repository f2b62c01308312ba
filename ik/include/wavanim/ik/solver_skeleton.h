// The poser on any rig (docs/poser.md#quaternion-rigs). The solver drives
// translation and Euler channels, whose Jacobians are analytic
// (fk_jacobian.h); glTF, FBX and ACL rigs rotate their joints by quaternion
// tracks. A SolverSkeleton stands in for such a rig: each quaternion joint
// becomes a ball joint of three Euler angles about its current rotation
// (pre-rotation = the current local rotation, angles 0 at the start), so a
// solve moves it by a small rotation vector-like offset and gimbal lock lies
// 90 degrees away from where it starts. Scale channels, and the translation
// channels of joints below the first animated one (glTF animates every
// joint's translation; the solve keeps bone lengths), are held at their
// current values. The root's translation (of the topmost animated joints: a
// glTF armature node above the hips has no channels) and every Euler channel
// are the rig's own.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "wavanim/runtime/skeleton.h"

namespace wavanim {

class SolverSkeleton {
 public:
  // `current`: one finite value per channel of `skeleton` (the pose the solve
  // starts from). Throws wavanim::Error otherwise.
  SolverSkeleton(const Skeleton& skeleton, std::span<const float> current);

  // The skeleton the poser solves on, and `current` in its channels.
  const std::shared_ptr<const Skeleton>& skeleton() const { return solver_; }
  const std::vector<float>& current() const { return current_solver_; }
  // Whether any channel was replaced or held: if not, the solver skeleton
  // has the rig's own channels.
  bool replaced_channels() const { return !ball_joints_.empty() || held_channels_; }

  // The rig's channel values for a solution of the solver skeleton:
  // quaternions on the current rotation's hemisphere, held channels as they were.
  std::vector<float> ToRig(std::span<const float> solver_values) const;

 private:
  struct BallJoint {
    int joint = 0;
    int first_solver_channel = 0;  // its X, Y, Z angles
    glm::dquat current{1.0, 0.0, 0.0, 0.0};
    int quaternion_channel[4] = {-1, -1, -1, -1};  // x, y, z, w in the rig's channels
  };
  std::shared_ptr<const Skeleton> solver_;
  std::vector<float> current_solver_, current_rig_;
  std::vector<int> solver_channel_of_;  // per rig channel: its solver channel, or -1 (quaternion, scale)
  std::vector<BallJoint> ball_joints_;
  bool held_channels_ = false;
};

}  // namespace wavanim

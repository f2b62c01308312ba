#include "wavanim/ik/solver_skeleton.h"

#include <cmath>

#include "wavanim/base/error.h"
#include "wavanim/runtime/rotation.h"

namespace wavanim {

SolverSkeleton::SolverSkeleton(const Skeleton& skeleton, std::span<const float> current) {
  if (current.size() != static_cast<std::size_t>(skeleton.channel_count()))
    throw Error("solver skeleton: " + std::to_string(current.size()) + " values for " + std::to_string(skeleton.channel_count()) + " channels");
  for (const float v : current)
    if (!std::isfinite(v)) throw Error("solver skeleton: the current pose has a non-finite value");
  current_rig_.assign(current.begin(), current.end());
  auto solver = std::make_shared<Skeleton>();
  solver->joints = skeleton.joints;
  solver->end_sites = skeleton.end_sites;
  solver_channel_of_.assign(current.size(), -1);
  std::vector<int> ball_of_joint(static_cast<std::size_t>(skeleton.joint_count()), -1);
  // The effective root: joints none of whose ancestors has a channel (a glTF
  // armature node above the hips has none). Their translation stays free.
  std::vector<char> animated(static_cast<std::size_t>(skeleton.joint_count()), 0), animated_above(animated.size(), 0);
  for (const Channel& ch : skeleton.channels) animated[static_cast<std::size_t>(ch.joint)] = 1;
  for (int j = 0; j < skeleton.joint_count(); ++j)  // parents come before their children
    if (const int p = skeleton.joints[static_cast<std::size_t>(j)].parent; p >= 0)
      animated_above[static_cast<std::size_t>(j)] = animated_above[static_cast<std::size_t>(p)] || animated[static_cast<std::size_t>(p)];
  for (int c = 0; c < skeleton.channel_count(); ++c) {
    const Channel& ch = skeleton.channels[c];
    Joint& joint = solver->joints[static_cast<std::size_t>(ch.joint)];
    if (IsScale(ch.type)) {  // held: the rest scale takes the current value
      joint.rest.scale[ChannelComponent(ch.type)] = current[c];
      held_channels_ = true;
      continue;
    }
    if (IsTranslation(ch.type) && animated_above[static_cast<std::size_t>(ch.joint)]) {  // bone lengths are held (glTF animates every joint's translation)
      joint.rest.translation[ChannelComponent(ch.type)] = current[c];
      held_channels_ = true;
      continue;
    }
    if (IsQuaternion(ch.type)) {
      int& b = ball_of_joint[static_cast<std::size_t>(ch.joint)];
      if (b < 0) {
        b = static_cast<int>(ball_joints_.size());
        BallJoint ball;
        ball.joint = ch.joint;
        ball.first_solver_channel = static_cast<int>(solver->channels.size());
        ball_joints_.push_back(ball);
        for (ChannelType t : {ChannelType::kEulerX, ChannelType::kEulerY, ChannelType::kEulerZ}) {
          solver->channels.push_back({ch.joint, t});
          current_solver_.push_back(0.0f);
        }
        joint.rotation_order = RotationOrder::XYZ;
        joint.post_rotation = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
      }
      ball_joints_[static_cast<std::size_t>(b)].quaternion_channel[ChannelComponent(ch.type)] = c;
      continue;
    }
    solver_channel_of_[static_cast<std::size_t>(c)] = static_cast<int>(solver->channels.size());
    solver->channels.push_back(ch);
    current_solver_.push_back(current[c]);
  }
  // Each ball joint starts at its current rotation (components the rig does not animate: the rest's).
  for (BallJoint& ball : ball_joints_) {
    const glm::quat rest = skeleton.joints[static_cast<std::size_t>(ball.joint)].rest.rotation;
    const float rest_xyzw[4] = {rest.x, rest.y, rest.z, rest.w};
    double q[4];
    for (int k = 0; k < 4; ++k) q[k] = ball.quaternion_channel[k] >= 0 ? current[ball.quaternion_channel[k]] : rest_xyzw[k];
    glm::dquat r(q[3], q[0], q[1], q[2]);
    if (!(glm::length(r) > 1e-12)) throw Error("solver skeleton: joint '" + skeleton.joints[ball.joint].name + "' has a zero quaternion");
    ball.current = glm::normalize(r);
    solver->joints[static_cast<std::size_t>(ball.joint)].pre_rotation = glm::quat(ball.current);
  }
  if (std::string e = solver->Finalize(); !e.empty()) throw Error("solver skeleton: " + e);
  solver_ = std::move(solver);
}

std::vector<float> SolverSkeleton::ToRig(std::span<const float> solver_values) const {
  if (solver_values.size() != current_solver_.size()) throw Error("solver skeleton: the solution has the wrong number of values");
  std::vector<float> out = current_rig_;
  for (std::size_t c = 0; c < out.size(); ++c)
    if (solver_channel_of_[c] >= 0) out[c] = solver_values[static_cast<std::size_t>(solver_channel_of_[c])];
  for (const BallJoint& ball : ball_joints_) {
    const std::size_t a = static_cast<std::size_t>(ball.first_solver_channel);
    const glm::dvec3 angles(solver_values[a], solver_values[a + 1], solver_values[a + 2]);
    glm::dquat q = glm::normalize(ball.current * EulerToQuat(RotationOrder::XYZ, angles));
    if (glm::dot(q, ball.current) < 0.0) q = -q;  // the hemisphere the track was on
    const double xyzw[4] = {q.x, q.y, q.z, q.w};
    for (int k = 0; k < 4; ++k)
      if (ball.quaternion_channel[k] >= 0) out[static_cast<std::size_t>(ball.quaternion_channel[k])] = static_cast<float>(xyzw[k]);
  }
  return out;
}

}  // namespace wavanim

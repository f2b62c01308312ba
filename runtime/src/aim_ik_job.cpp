#include "wavanim/runtime/aim_ik_job.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

namespace {

// The shortest-arc rotation taking unit vector a onto unit vector b (a half
// turn about an axis perpendicular to a when they are opposite).
glm::quat ShortestArc(const glm::vec3& a, const glm::vec3& b) {
  const float d = glm::dot(a, b);
  if (d < -0.999999f) {
    glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), a);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0, 1, 0), a);
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

// The rotation part of a rigid model matrix.
glm::quat RotationOf(const glm::mat4& m) { return glm::normalize(glm::quat_cast(glm::mat3(m))); }

// Steps a completing joint may take (the miss shrinks geometrically: four
// leave it below 1e-4 of the target's distance for a head 0.4 m above the
// pivot and a target 1 m away).
constexpr int kCompletingSteps = 6;

// q scaled to `weight` of its angle and clamped to `max_angle`; *taken: the angle it turns.
glm::quat Scaled(glm::quat q, float weight, float max_angle, float* taken) {
  if (q.w < 0.0f) q = -q;  // the short way round
  const glm::vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  const float angle = 2.0f * std::atan2(s, q.w);  // (acos(w) loses small angles in float)
  const float wanted = std::min(angle * weight, max_angle);
  *taken = wanted;
  if (s < 1e-9f) return glm::quat(1, 0, 0, 0);
  return glm::angleAxis(wanted, v / s);
}

}  // namespace

bool AimIkJob::Validate() const {
  if (skeleton == nullptr || chain.empty() || weights.size() != chain.size()) return false;
  if (!max_angles.empty() && max_angles.size() != chain.size()) return false;
  const int n = skeleton->joint_count();
  if (local.size() < static_cast<std::size_t>(n) || model.size() < static_cast<std::size_t>(n)) return false;
  if (!(glm::dot(forward, forward) > 0.0f) || !std::isfinite(target.x + target.y + target.z) || !std::isfinite(offset.x + offset.y + offset.z))
    return false;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (chain[i] < 0 || chain[i] >= n || !(weights[i] >= 0.0f && weights[i] <= 1.0f)) return false;
    if (!max_angles.empty() && !(max_angles[i] >= 0.0f)) return false;
    if (i == 0) continue;
    // chain[i] must be an ancestor of chain[i - 1].
    int j = skeleton->joints[chain[i - 1]].parent;
    while (j >= 0 && j != chain[i]) j = skeleton->joints[j].parent;
    if (j != chain[i]) return false;
  }
  return true;
}

bool AimIkJob::Run() const {
  if (!Validate()) return false;
  const glm::vec3 unit_forward = glm::normalize(forward);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (weights[i] <= 0.0f) continue;
    const int joint = chain[i];
    const int parent = skeleton->joints[joint].parent;
    // One step aims the ray's point at the target's distance; the ray's
    // origin swings with the joint, so a last joint at full weight repeats
    // the step (each one shrinks the miss by about the origin's distance
    // from the joint over the target's), within what its limit has left.
    const bool completes = i + 1 == chain.size() && weights[i] >= 1.0f;
    float budget = max_angles.empty() ? 3.14159265f : max_angles[i];
    // The ray's joint relative to this one does not change while this one
    // turns: its steps move only this joint's matrix, the subtree follows once.
    const glm::mat4 parent_model = parent < 0 ? glm::mat4(1.0f) : model[parent];
    const glm::mat4 relative = glm::inverse(model[joint]) * model[chain[0]];
    glm::mat4 joint_model = model[joint];
    bool turned = false;
    for (int step = 0; step < (completes ? kCompletingSteps : 1) && budget > 0.0f; ++step) {
      // The ray now (its joint moved with the corrections of the joints above, and this one's steps).
      const glm::mat4 eye = joint_model * relative;
      const glm::vec3 origin = glm::vec3(eye * glm::vec4(offset, 1.0f));
      const glm::vec3 direction = glm::normalize(glm::mat3(eye) * unit_forward);
      // Aim from this joint: the ray's point at the target's distance onto the target.
      const glm::vec3 pivot = Position(joint_model);
      const glm::vec3 reach = origin + direction * glm::length(target - origin) - pivot;
      const glm::vec3 wanted = target - pivot;
      if (glm::dot(reach, reach) < 1e-12f || glm::dot(wanted, wanted) < 1e-12f) break;
      float angle = 0.0f;
      const glm::quat turn = Scaled(ShortestArc(glm::normalize(reach), glm::normalize(wanted)), weights[i], budget, &angle);
      if (angle < 1e-9f) break;
      budget -= angle;
      // A model-space turn about the joint is, in its parent's frame, P^-1 turn P.
      const glm::quat parent_rotation = parent < 0 ? glm::quat(1, 0, 0, 0) : RotationOf(parent_model);
      local[joint].rotation = glm::normalize(glm::inverse(parent_rotation) * turn * parent_rotation * local[joint].rotation);
      joint_model = parent_model * ToMatrix(local[joint]);
      turned = true;
    }
    if (turned) LocalToModelFrom<float>(*skeleton, joint, local, model);
  }
  return true;
}

}  // namespace wavanim

#include "wavanim/runtime/blending_job.h"

#include <cmath>

namespace wavanim {

namespace {

bool LayerValid(const BlendLayer& l, std::size_t joints) {
  return l.pose.size() >= joints && (l.joint_weights.empty() || l.joint_weights.size() >= joints) && std::isfinite(l.weight);
}

float Weight(const BlendLayer& l, std::size_t j) { return l.joint_weights.empty() ? l.weight : l.weight * l.joint_weights[j]; }

glm::quat Nlerp(const glm::quat& a, const glm::quat& b, float t) {
  const glm::quat bb = glm::dot(a, b) < 0.0f ? -b : b;
  return glm::normalize(a * (1.0f - t) + bb * t);
}

}  // namespace

bool BlendingJob::Validate() const {
  const std::size_t n = output.size();
  if (rest_pose.size() < n || !(threshold >= 0.0f)) return false;
  for (const auto* group : {&layers, &override_layers, &additive_layers})
    for (const BlendLayer& l : *group)
      if (!LayerValid(l, n)) return false;
  return true;
}

bool BlendingJob::Run() const {
  if (!Validate()) return false;
  const std::size_t n = output.size();
  for (std::size_t j = 0; j < n; ++j) {
    glm::quat r(0, 0, 0, 0);
    glm::vec3 t(0.0f), s(0.0f);
    float total = 0.0f;
    int contributions = 0;
    const Transform* only = nullptr;  // the contribution, while there is exactly one
    auto add = [&](const Transform& x, float w) {
      if (contributions++ == 0) only = &x;
      const glm::quat q = glm::dot(only->rotation, x.rotation) < 0.0f ? -x.rotation : x.rotation;
      r = r + q * w;
      t += w * x.translation;
      s += w * x.scale;
      total += w;
    };
    for (const BlendLayer& l : layers) {
      const float w = Weight(l, j);
      if (w > 0.0f) add(l.pose[j], w);
    }
    if (total < threshold) add(rest_pose[j], threshold - total);
    Transform x;
    if (contributions == 1) {
      x = *only;  // a weighted mean of one transform is that transform (the layered-blend common case)
    } else if (total > 0.0f) {
      const float inverse = 1.0f / total;
      x.rotation = glm::normalize(r);
      x.translation = t * inverse;
      x.scale = s * inverse;
    } else {
      x = rest_pose[j];
    }
    for (const BlendLayer& l : override_layers) {
      const float w = Weight(l, j);
      if (w <= 0.0f) continue;
      const Transform& o = l.pose[j];
      if (w >= 1.0f) {
        x = o;
        continue;
      }
      x.rotation = Nlerp(x.rotation, o.rotation, w);
      x.translation += w * (o.translation - x.translation);
      x.scale += w * (o.scale - x.scale);
    }
    for (const BlendLayer& l : additive_layers) {
      const float w = Weight(l, j);
      if (w == 0.0f) continue;
      const Transform& d = l.pose[j];
      x.rotation = glm::normalize(x.rotation * Nlerp(glm::quat(1, 0, 0, 0), d.rotation, w));
      x.translation += w * d.translation;
      x.scale *= glm::vec3(1.0f) + w * (d.scale - glm::vec3(1.0f));
    }
    output[j] = x;
  }
  return true;
}

void MakeAdditiveDelta(std::span<const Transform> pose, std::span<const Transform> reference, std::span<Transform> delta) {
  for (std::size_t j = 0; j < delta.size(); ++j) {
    delta[j].rotation = glm::normalize(glm::inverse(reference[j].rotation) * pose[j].rotation);
    delta[j].translation = pose[j].translation - reference[j].translation;
    const glm::vec3 rs = reference[j].scale;
    delta[j].scale = glm::vec3(rs.x != 0 ? pose[j].scale.x / rs.x : 1.0f, rs.y != 0 ? pose[j].scale.y / rs.y : 1.0f,
                               rs.z != 0 ? pose[j].scale.z / rs.z : 1.0f);
  }
}

void RestPose(const Skeleton& skeleton, std::span<Transform> out) {
  for (int j = 0; j < skeleton.joint_count(); ++j) out[j] = skeleton.joints[j].rest;
}

}  // namespace wavanim

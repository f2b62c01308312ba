#include "wavanim/runtime/signal_pose.h"

#include <cmath>

namespace wavanim {

glm::quat RotationVectorToQuat(const glm::vec3& v) {
  const float angle = glm::length(v);
  if (angle < 1e-8f) return glm::normalize(glm::quat(1.0f, 0.5f * v.x, 0.5f * v.y, 0.5f * v.z));
  const float s = std::sin(0.5f * angle) / angle;
  return glm::quat(std::cos(0.5f * angle), s * v.x, s * v.y, s * v.z);
}

glm::vec3 QuatToRotationVector(const glm::quat& q_in) {
  glm::quat q = q_in.w < 0.0f ? -q_in : q_in;
  const glm::vec3 xyz(q.x, q.y, q.z);
  const float s = glm::length(xyz);
  if (s < 1e-8f) return 2.0f * xyz;
  const float angle = 2.0f * std::atan2(s, q.w);
  return xyz * (angle / s);
}

void SignalsToLocalPose(const WaveletClip& clip, const Skeleton& skeleton, const float* values0, const float* values1,
                        float alpha, std::span<const std::uint8_t> mask, std::span<Transform> output) {
  const auto joints = clip.joints();
  const auto signals = clip.signals();
  for (int j = 0; j < clip.joint_count(); ++j) {
    if (!mask.empty() && mask[j] == 0) continue;
    const Joint& joint = skeleton.joints[j];
    const wclip::JointEntry& je = joints[j];
    Transform x = joint.rest;
    glm::vec3 angles(0.0f);
    for (int i = je.first_signal; i < je.first_signal + je.signal_count; ++i) {
      const float v = values1 ? values0[i] + alpha * (values1[i] - values0[i]) : values0[i];
      const int kind = signals[i].kind;
      if (kind <= static_cast<int>(wclip::SignalKind::kTranslationZ)) x.translation[kind] = v;
      else if (kind <= static_cast<int>(wclip::SignalKind::kRotationVectorZ)) angles[(kind - 3) % 3] = v;
      else x.scale[kind - static_cast<int>(wclip::SignalKind::kScaleX)] = v;
    }
    switch (static_cast<wclip::RotationSource>(je.rotation_source)) {
      case wclip::RotationSource::kRest: break;
      case wclip::RotationSource::kEuler:
        x.rotation = joint.pre_rotation * EulerToQuat<float>(joint.rotation_order, angles) * joint.post_rotation;
        break;
      case wclip::RotationSource::kRotationVector: x.rotation = RotationVectorToQuat(angles); break;
    }
    output[j] = x;
  }
}

}  // namespace wavanim

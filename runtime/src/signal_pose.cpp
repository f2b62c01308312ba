#include "wavanim/runtime/signal_pose.h"

#include <algorithm>
#include <cmath>

#include "wavanim/runtime/sincos_batch.h"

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

// Joints are converted in chunks: gather every joint's signals and half
// angles, one vectorised sincos over the chunk, then the quaternions.
void SignalsToLocalPose(const WaveletClip& clip, const Skeleton& skeleton, const float* values0, const float* values1,
                        float alpha, std::span<const std::uint8_t> mask, std::span<Transform> output) {
  constexpr int kChunk = 16;
  const glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);
  const auto joints = clip.joints();
  const auto signals = clip.signals();
  for (int first = 0; first < clip.joint_count(); first += kChunk) {
    const int end = std::min(first + kChunk, clip.joint_count());
    float half[kChunk * 3], half_sin[kChunk * 3], half_cos[kChunk * 3];
    glm::vec3 rotation_vector[kChunk];
    for (int j = first; j < end; ++j) {
      const int c = j - first;
      half[3 * c] = half[3 * c + 1] = half[3 * c + 2] = 0.0f;
      if (!mask.empty() && mask[j] == 0) continue;
      const wclip::JointEntry& je = joints[j];
      Transform& x = output[j];
      x = skeleton.joints[j].rest;
      glm::vec3 angles(0.0f);
      for (int i = je.first_signal; i < je.first_signal + je.signal_count; ++i) {
        const wclip::SignalEntry& e = signals[i];
        float v;
        if (e.flags & wclip::kAnimated) v = values1 ? values0[e.index] + alpha * (values1[e.index] - values0[e.index]) : values0[e.index];
        else v = clip.ConstantValue(e);
        const int kind = e.kind;
        if (kind <= static_cast<int>(wclip::SignalKind::kTranslationZ)) x.translation[kind] = v;
        else if (kind <= static_cast<int>(wclip::SignalKind::kRotationVectorZ)) angles[(kind - 3) % 3] = v;
        else x.scale[kind - static_cast<int>(wclip::SignalKind::kScaleX)] = v;
      }
      if (je.rotation_source == static_cast<std::uint8_t>(wclip::RotationSource::kEuler)) {
        for (int a = 0; a < 3; ++a) half[3 * c + a] = 0.5f * angles[a];
      } else if (je.rotation_source == static_cast<std::uint8_t>(wclip::RotationSource::kRotationVector)) {
        rotation_vector[c] = angles;
        half[3 * c] = 0.5f * glm::length(angles);
      }
    }
    SinCosBatch(half, half_sin, half_cos, 3 * (end - first));
    for (int j = first; j < end; ++j) {
      const int c = j - first;
      if (!mask.empty() && mask[j] == 0) continue;
      const Joint& joint = skeleton.joints[j];
      switch (static_cast<wclip::RotationSource>(joints[j].rotation_source)) {
        case wclip::RotationSource::kRest: break;
        case wclip::RotationSource::kEuler: {
          glm::quat q = EulerHalfAnglesToQuat(joint.rotation_order, half_sin + 3 * c, half_cos + 3 * c);
          // Most skeletons (BVH, ASF) have no pre/post rotations: skip the two products.
          if (joint.pre_rotation != kIdentity) q = joint.pre_rotation * q;
          if (joint.post_rotation != kIdentity) q = q * joint.post_rotation;
          output[j].rotation = q;
          break;
        }
        case wclip::RotationSource::kRotationVector: {
          const glm::vec3 v = rotation_vector[c];
          const float angle = 2.0f * half[3 * c];
          // sin(angle / 2) / angle, by its series near 0.
          const float s = angle < 1e-4f ? 0.5f - angle * angle / 48.0f : half_sin[3 * c] / angle;
          output[j].rotation = glm::normalize(glm::quat(half_cos[3 * c], s * v.x, s * v.y, s * v.z));
          break;
        }
      }
    }
  }
}

}  // namespace wavanim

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

// Joints are converted in chunks of kChunk, in passes that the compiler
// vectorises where it matters: gather each joint's signals (translation and
// scale straight into the output, the three rotation signals into SoA
// arrays); the lengths of the rotation vectors; one sincos over all half
// angles (x/2, y/2, z/2 for Euler joints, |v|/2 for rotation vectors); then
// the quaternions.
void SignalsToLocalPose(const WaveletClip& clip, const Skeleton& skeleton, const float* values0, const float* values1,
                        float alpha, std::span<const std::uint8_t> mask, std::span<Transform> output) {
  constexpr int kChunk = 16;
  const glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);
  const auto joints = clip.joints();
  const auto signals = clip.signals();
  for (int first = 0; first < clip.joint_count(); first += kChunk) {
    const int count = std::min(kChunk, clip.joint_count() - first);
    // half[a * kChunk + c]: a = 0..2 the axes' half angles, a = 3 half the rotation-vector length.
    float rotation[3][kChunk] = {}, length[kChunk], half[4 * kChunk], half_sin[4 * kChunk], half_cos[4 * kChunk];
    for (int c = 0; c < count; ++c) {
      const int j = first + c;
      if (!mask.empty() && mask[j] == 0) continue;
      const wclip::JointEntry& je = joints[j];
      Transform& x = output[j];
      x = skeleton.joints[j].rest;
      for (int i = je.first_signal; i < je.first_signal + je.signal_count; ++i) {
        const wclip::SignalEntry& e = signals[i];
        float v;
        if (e.flags & wclip::kAnimated) v = values1 ? values0[e.index] + alpha * (values1[e.index] - values0[e.index]) : values0[e.index];
        else v = clip.ConstantValue(e);
        const int kind = e.kind;
        if (kind <= static_cast<int>(wclip::SignalKind::kTranslationZ)) x.translation[kind] = v;
        else if (kind <= static_cast<int>(wclip::SignalKind::kRotationVectorZ)) rotation[(kind - 3) % 3][c] = v;
        else x.scale[kind - static_cast<int>(wclip::SignalKind::kScaleX)] = v;
      }
    }
    for (int c = 0; c < kChunk; ++c) {
      length[c] = std::sqrt(rotation[0][c] * rotation[0][c] + rotation[1][c] * rotation[1][c] + rotation[2][c] * rotation[2][c]);
      for (int a = 0; a < 3; ++a) half[a * kChunk + c] = 0.5f * rotation[a][c];
      half[3 * kChunk + c] = 0.5f * length[c];
    }
    SinCosBatch(half, half_sin, half_cos, 4 * kChunk);
    for (int c = 0; c < count; ++c) {
      const int j = first + c;
      if (!mask.empty() && mask[j] == 0) continue;
      const Joint& joint = skeleton.joints[j];
      switch (static_cast<wclip::RotationSource>(joints[j].rotation_source)) {
        case wclip::RotationSource::kRest: break;
        case wclip::RotationSource::kEuler: {
          const float s[3] = {half_sin[c], half_sin[kChunk + c], half_sin[2 * kChunk + c]};
          const float k[3] = {half_cos[c], half_cos[kChunk + c], half_cos[2 * kChunk + c]};
          glm::quat q = EulerHalfAnglesToQuat(joint.rotation_order, s, k);
          // Most skeletons (BVH, ASF) have no pre/post rotations: skip the two products.
          if (joint.pre_rotation != kIdentity) q = joint.pre_rotation * q;
          if (joint.post_rotation != kIdentity) q = q * joint.post_rotation;
          output[j].rotation = q;
          break;
        }
        case wclip::RotationSource::kRotationVector: {
          // exp(v) = (cos |v|/2, sin(|v|/2) / |v| * v), the factor by its series near 0.
          const float angle = length[c];
          const float f = angle < 1e-4f ? 0.5f - angle * angle / 48.0f : half_sin[3 * kChunk + c] / angle;
          output[j].rotation = glm::quat(half_cos[3 * kChunk + c], f * rotation[0][c], f * rotation[1][c], f * rotation[2][c]);
          break;
        }
      }
    }
  }
}

}  // namespace wavanim

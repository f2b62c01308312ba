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

// Slot of each SignalKind: translation 0-2, rotation 3-5 (Euler angles or a
// rotation vector; a joint has one rotation source), scale 6-8.
int SlotOfSignalKind(int signal_kind) {
  static constexpr std::uint8_t kSlot[wclip::kSignalKindCount] = {0, 1, 2, 3, 4, 5, 3, 4, 5, 6, 7, 8};
  return kSlot[signal_kind];
}

// Without a branch per signal: a constant reads the constant table with
// weight 0 for the interpolation, an animated signal the two decoded frames
// (a branch on each signal's kind and flags cost more than the decode).
void GatherJointSlots(const WaveletClip& clip, const Skeleton& skeleton, int j, const float* values0, const float* values1, float alpha,
                      float* slot) {
  const wclip::JointEntry& je = clip.joints()[j];
  const Transform& rest = skeleton.joints[j].rest;
  const wclip::SignalEntry* signals = clip.signals().data();
  const float* constants = clip.constants().data();
  for (int k = 0; k < 3; ++k) slot[k] = rest.translation[k], slot[3 + k] = 0.0f, slot[6 + k] = rest.scale[k];
  const std::uint16_t* positions = clip.value_positions();
  const wclip::SignalEntry* end = signals + je.first_signal + je.signal_count;
  for (const wclip::SignalEntry* e = signals + je.first_signal; e < end; ++e) {
    const bool animated = (e->flags & wclip::kAnimated) != 0;
    const float* a = animated ? values0 : constants;
    const float* b = animated ? values1 : constants;
    const int i = animated ? positions[e->index] : e->index;
    const float va = a[i];
    slot[SlotOfSignalKind(e->kind)] = va + alpha * (b[i] - va);
  }
}

namespace {

constexpr int kChunk = 16;

// Converts the gathered slots of the joints list[0..count) (count <= kChunk),
// whose rotation sources are rotation_source[0..count), into their transforms:
// - the half angles the chunk needs (three per Euler joint, one per
//   rotation-vector joint, none for rest rotations), read from the slots only
//   once every joint is gathered: the slots are written one float at a time,
//   and reading them back wider right away stalls on store forwarding;
// - one vectorised sincos over those half angles;
// - the output transforms.
void SlotsToTransforms(const Skeleton& skeleton, const std::uint16_t* list, const std::uint8_t* rotation_source, int count,
                       const float (*slots)[9], std::span<Transform> output) {
  const glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);
  float half[3 * kChunk], half_sin[3 * kChunk], half_cos[3 * kChunk];
  std::uint8_t half_at[kChunk];  // the joint's first entry in half[]
  int halves = 0;
  for (int c = 0; c < count; ++c) {
    const float* slot = slots[c];
    half_at[c] = static_cast<std::uint8_t>(halves);
    switch (static_cast<wclip::RotationSource>(rotation_source[c])) {
      case wclip::RotationSource::kRest: break;
      case wclip::RotationSource::kEuler:
        for (int k = 0; k < 3; ++k) half[halves++] = 0.5f * slot[3 + k];
        break;
      case wclip::RotationSource::kRotationVector:
        half[halves++] = 0.5f * std::sqrt(slot[3] * slot[3] + slot[4] * slot[4] + slot[5] * slot[5]);
        break;
    }
  }
  SinCosBatch(half, half_sin, half_cos, halves);
  for (int c = 0; c < count; ++c) {
    const int j = list[c];
    const Joint& joint = skeleton.joints[j];
    const float* slot = slots[c];
    const int h = half_at[c];
    Transform& x = output[j];
    x.translation = glm::vec3(slot[0], slot[1], slot[2]);
    x.scale = glm::vec3(slot[6], slot[7], slot[8]);
    switch (static_cast<wclip::RotationSource>(rotation_source[c])) {
      case wclip::RotationSource::kRest: x.rotation = joint.rest.rotation; break;
      case wclip::RotationSource::kEuler: {
        glm::quat q = EulerHalfAnglesToQuat(joint.rotation_order, half_sin + h, half_cos + h);
        // Most skeletons (BVH, ASF) have no pre/post rotations: skip the two products.
        if (joint.pre_rotation != kIdentity) q = joint.pre_rotation * q;
        if (joint.post_rotation != kIdentity) q = q * joint.post_rotation;
        x.rotation = q;
        break;
      }
      case wclip::RotationSource::kRotationVector: {
        // exp(v) = (cos |v|/2, sin(|v|/2) / |v| * v), the factor by its series near 0.
        const float angle = 2.0f * half[h];
        const float f = angle < 1e-4f ? 0.5f - angle * angle / 48.0f : half_sin[h] / angle;
        x.rotation = glm::quat(half_cos[h], f * slot[3], f * slot[4], f * slot[5]);
        break;
      }
    }
  }
}

// Every joint not masked out, each gathered from all its signals.
void ConvertAllJoints(const WaveletClip& clip, const Skeleton& skeleton, const float* values0, const float* values1, float alpha,
                      std::span<const std::uint8_t> mask, std::span<Transform> output) {
  std::uint16_t list[kChunk];
  std::uint8_t source[kChunk];
  float slots[kChunk][9];
  int n = 0;
  const int joint_count = clip.joint_count();
  const auto joints = clip.joints();
  for (int j = 0; j < joint_count; ++j) {
    if (!mask.empty() && mask[j] == 0) continue;
    GatherJointSlots(clip, skeleton, j, values0, values1, alpha, slots[n]);
    source[n] = joints[j].rotation_source;
    list[n++] = static_cast<std::uint16_t>(j);
    if (n == kChunk) SlotsToTransforms(skeleton, list, source, n, slots, output), n = 0;
  }
  if (n > 0) SlotsToTransforms(skeleton, list, source, n, slots, output);
}

// The animated joints not masked out, with kSlots base slots per joint (6:
// the scale slots are 1): their slots copied from the base pose and only
// their animated signals gathered. kSlots is a template parameter so that the
// copy is a fixed-size one.
template <int kSlots>
void ConvertAnimatedJointSlots(const Skeleton& skeleton, const ClipBasePose& base, const float* values0,
                               const float* values1, float alpha, std::span<const std::uint8_t> mask, std::span<Transform> output) {
  const auto animated = base.animated_joints();
  const std::uint8_t* sources = base.animated_rotation_sources().data();
  const float* base_slots = base.slots().data();
  const ClipBasePose::SignalSlot* signal_slots = base.signal_slots().data();
  const std::uint32_t* slot_begin = base.slot_begin().data();
  std::uint16_t list[kChunk];
  std::uint8_t source[kChunk];
  float slots[kChunk][9];
  int n = 0;
  for (std::size_t k = 0; k < animated.size(); ++k) {
    const int j = animated[k];
    if (!mask.empty() && mask[j] == 0) continue;
    float* slot = slots[n];
    std::copy(base_slots + kSlots * k, base_slots + kSlots * k + kSlots, slot);
    if constexpr (kSlots == 6) slot[6] = slot[7] = slot[8] = 1.0f;
    for (std::uint32_t i = slot_begin[k]; i < slot_begin[k + 1]; ++i) {
      const float va = values0[signal_slots[i].value];
      slot[signal_slots[i].slot] = va + alpha * (values1[signal_slots[i].value] - va);
    }
    source[n] = sources[k];
    list[n++] = static_cast<std::uint16_t>(j);
    if (n == kChunk) SlotsToTransforms(skeleton, list, source, n, slots, output), n = 0;
  }
  if (n > 0) SlotsToTransforms(skeleton, list, source, n, slots, output);
}

// The base pose's static joints, then its animated joints, those not masked out.
void ConvertAnimatedJoints(const Skeleton& skeleton, const ClipBasePose& base, const float* values0,
                           const float* values1, float alpha, std::span<const std::uint8_t> mask, std::span<Transform> output) {
  const auto static_joints = base.static_joints();
  const Transform* b = base.static_transforms().data();
  for (std::size_t k = 0; k < static_joints.size(); ++k)
    if (mask.empty() || mask[static_joints[k]] != 0) output[static_joints[k]] = b[k];
  if (base.slots_per_joint() == 6) ConvertAnimatedJointSlots<6>(skeleton, base, values0, values1, alpha, mask, output);
  else ConvertAnimatedJointSlots<9>(skeleton, base, values0, values1, alpha, mask, output);
}

}  // namespace

void SignalsToLocalPose(const WaveletClip& clip, const Skeleton& skeleton, const ClipBasePose* base, const float* values0,
                        const float* values1, float alpha, std::span<const std::uint8_t> mask, std::span<Transform> output) {
  if (values1 == nullptr) values1 = values0, alpha = 0.0f;
  if (base) ConvertAnimatedJoints(skeleton, *base, values0, values1, alpha, mask, output);
  else ConvertAllJoints(clip, skeleton, values0, values1, alpha, mask, output);
}

}  // namespace wavanim

#include "wavanim/bake/pose_clip_writer.h"

#include "wavanim/runtime/local_pose.h"

namespace wavanim {

PoseClipWriter::PoseClipWriter(Clip* clip)
    : clip_(clip),
      previous_euler_(static_cast<std::size_t>(clip->skeleton->joint_count()), glm::dvec3(0.0)),
      previous_quaternion_(previous_euler_.size(), glm::dquat(1.0, 0.0, 0.0, 0.0)) {}

void PoseClipWriter::Store(int f, std::span<const TransformT<double>> local) {
  const Skeleton& s = *clip_->skeleton;
  for (int j = 0; j < s.joint_count(); ++j) {
    const JointChannelIndices& idx = s.joint_channels(j);
    for (int a = 0; a < 3; ++a) {
      if (const int c = idx[static_cast<int>(ChannelType::kTranslationX) + a]; c >= 0) clip_->channel(c)[f] = static_cast<float>(local[j].translation[a]);
      if (const int c = idx[static_cast<int>(ChannelType::kScaleX) + a]; c >= 0) clip_->channel(c)[f] = static_cast<float>(local[j].scale[a]);
    }
    if (s.HasEulerRotation(j)) {
      const Joint& joint = s.joints[j];
      const glm::dquat e = glm::conjugate(glm::dquat(joint.pre_rotation)) * local[j].rotation * glm::conjugate(glm::dquat(joint.post_rotation));
      const glm::dvec3 angles = QuatToEulerNear<double>(joint.rotation_order, e, previous_euler_[j]);
      previous_euler_[j] = angles;
      for (int a = 0; a < 3; ++a)
        if (const int c = idx[static_cast<int>(ChannelType::kEulerX) + a]; c >= 0) clip_->channel(c)[f] = static_cast<float>(angles[a]);
    } else if (s.HasQuaternionRotation(j)) {
      glm::dquat q = local[j].rotation;
      if (glm::dot(q, previous_quaternion_[j]) < 0.0) q = -q;
      previous_quaternion_[j] = q;
      const double v[4] = {q.x, q.y, q.z, q.w};
      for (int a = 0; a < 4; ++a) clip_->channel(idx[static_cast<int>(ChannelType::kQuaternionX) + a])[f] = static_cast<float>(v[a]);
    }
  }
}

}  // namespace wavanim

#include "wavanim/runtime/local_pose.h"

#include <cmath>

namespace wavanim {

template <typename T>
TransformT<T> ComputeJointLocal(const Skeleton& skeleton, int j, const float* values, std::size_t stride) {
  auto value = [&](std::int32_t c) { return static_cast<T>(values[static_cast<std::size_t>(c) * stride]); };
  {
    const Joint& joint = skeleton.joints[j];
    const JointChannelIndices& idx = skeleton.joint_channels(j);
    TransformT<T> x;
    x.translation = glm::vec<3, T>(joint.rest.translation);
    x.scale = glm::vec<3, T>(joint.rest.scale);
    for (int a = 0; a < 3; ++a) {
      const std::int32_t t = idx[static_cast<int>(ChannelType::kTranslationX) + a];
      if (t >= 0) x.translation[a] = value(t);
      const std::int32_t s = idx[static_cast<int>(ChannelType::kScaleX) + a];
      if (s >= 0) x.scale[a] = value(s);
    }
    const std::int32_t qw = idx[static_cast<int>(ChannelType::kQuaternionW)];
    if (qw >= 0) {
      glm::qua<T> q(value(qw), value(idx[static_cast<int>(ChannelType::kQuaternionX)]),
                    value(idx[static_cast<int>(ChannelType::kQuaternionY)]),
                    value(idx[static_cast<int>(ChannelType::kQuaternionZ)]));
      const T len = glm::length(q);
      x.rotation = len > T(0) ? q / len : glm::qua<T>(T(1), T(0), T(0), T(0));
    } else if (skeleton.HasEulerRotation(j)) {
      glm::vec<3, T> angles(T(0));
      for (int a = 0; a < 3; ++a) {
        const std::int32_t r = idx[static_cast<int>(ChannelType::kEulerX) + a];
        if (r >= 0) angles[a] = value(r);
      }
      x.rotation = glm::qua<T>(joint.pre_rotation) * EulerToQuat<T>(joint.rotation_order, angles) *
                   glm::qua<T>(joint.post_rotation);
    } else {
      x.rotation = glm::qua<T>(joint.rest.rotation);
    }
    return x;
  }
}

template <typename T>
void ComputeLocalPose(const Skeleton& skeleton, const float* values, std::size_t stride, std::span<TransformT<T>> out) {
  const int n = skeleton.joint_count();
  for (int j = 0; j < n; ++j) out[j] = ComputeJointLocal<T>(skeleton, j, values, stride);
}

template TransformT<float> ComputeJointLocal<float>(const Skeleton&, int, const float*, std::size_t);
template TransformT<double> ComputeJointLocal<double>(const Skeleton&, int, const float*, std::size_t);
template void ComputeLocalPose<float>(const Skeleton&, const float*, std::size_t, std::span<TransformT<float>>);
template void ComputeLocalPose<double>(const Skeleton&, const float*, std::size_t, std::span<TransformT<double>>);

}  // namespace wavanim

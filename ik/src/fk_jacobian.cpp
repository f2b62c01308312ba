#include "wavanim/ik/fk_jacobian.h"

#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

FkJacobian::FkJacobian(const Skeleton& skeleton)
    : skeleton_(skeleton),
      values_(skeleton.channels.size(), 0.0f),
      local_(skeleton.joints.size()),
      model_(skeleton.joints.size(), glm::dmat4(1.0)) {}

void FkJacobian::SetPose(std::span<const float> values) {
  std::copy(values.begin(), values.end(), values_.begin());
  ComputeLocalPose<double>(skeleton_, values_.data(), 1, local_);
  LocalToModel<double>(skeleton_, local_, model_);
}

glm::dvec3 FkJacobian::PointPosition(int joint, const glm::dvec3& local_point) const {
  return glm::dvec3(model_[joint] * glm::dvec4(local_point, 1.0));
}

void FkJacobian::PointJacobian(int joint, const glm::dvec3& local_point,
                               Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> out) const {
  out.setZero();
  const glm::dvec3 p = PointPosition(joint, local_point);
  for (int k = joint; k >= 0; k = skeleton_.joints[k].parent) {
    const Joint& jk = skeleton_.joints[k];
    const glm::dmat3 parent_linear = jk.parent >= 0 ? glm::dmat3(model_[jk.parent]) : glm::dmat3(1.0);
    const JointChannelIndices& idx = skeleton_.joint_channels(k);
    for (int a = 0; a < 3; ++a) {  // translation channels
      const int c = idx[static_cast<int>(ChannelType::kTranslationX) + a];
      if (c < 0) continue;
      const glm::dvec3 d = parent_linear[a];
      out.col(c) << d.x, d.y, d.z;
    }
    if (!skeleton_.HasEulerRotation(k)) continue;
    const glm::dvec3 origin = Position(model_[k]);
    const glm::dvec3 v_parent = glm::inverse(parent_linear) * (p - origin);
    const auto axes = RotationOrderAxes(jk.rotation_order);
    glm::dquat prefix = glm::dquat(jk.pre_rotation);  // Pre * R_a * ... up to the current axis
    for (const int axis : axes) {
      const int c = idx[static_cast<int>(ChannelType::kEulerX) + axis];
      const double angle = c >= 0 ? values_[c] : 0.0;
      if (c >= 0) {
        glm::dvec3 e(0.0);
        e[axis] = 1.0;
        const glm::dvec3 u = prefix * e;
        const glm::dvec3 d = parent_linear * glm::cross(u, v_parent);
        out.col(c) << d.x, d.y, d.z;
      }
      prefix = prefix * AxisRotation<double>(axis, angle);
    }
  }
}

}  // namespace wavanim

#include "wavanim/ik/root_alignment.h"

#include <Eigen/SVD>
#include <glm/gtc/quaternion.hpp>

#include "wavanim/ik/fk_jacobian.h"
#include "wavanim/runtime/rotation.h"

namespace wavanim {

void AlignRootToPoints(const Skeleton& skeleton, std::span<float> values, std::span<const BodyPoint> points, std::span<const glm::dvec3> targets) {
  if (points.empty() || points.size() != targets.size()) return;
  FkJacobian fk(skeleton);
  fk.SetPose(values);
  std::vector<glm::dvec3> p(points.size());
  glm::dvec3 cs(0.0), ct(0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    p[i] = fk.PointPosition(points[i].joint, points[i].offset);
    cs += p[i];
    ct += targets[i];
  }
  cs /= static_cast<double>(points.size());
  ct /= static_cast<double>(points.size());
  // Kabsch: R = V diag(1, 1, det(V U^T)) U^T from H = sum (p - cs)(t - ct)^T.
  glm::dmat3 rotation(1.0);
  if (points.size() >= 3) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const glm::dvec3 a = p[i] - cs, b = targets[i] - ct;
      h += Eigen::Vector3d(a.x, a.y, a.z) * Eigen::Vector3d(b.x, b.y, b.z).transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) rotation[c][k] = r(k, c);
  }
  // The root's model transform M becomes (R, ct - R cs) M. Its translation
  // channels move by the change of its origin (whatever its offset).
  const glm::dmat4& root = fk.model()[0];
  const glm::dvec3 translation = rotation * glm::dvec3(root[3]) + (ct - rotation * cs);
  const JointChannelIndices& idx = skeleton.joint_channels(0);
  for (int a = 0; a < 3; ++a)
    if (const int t = idx[static_cast<int>(ChannelType::kTranslationX) + a]; t >= 0)
      values[static_cast<std::size_t>(t)] += static_cast<float>(translation[a] - root[3][a]);
  if (points.size() < 3) return;  // translation only
  // Its Euler channels: the turned rotation without the joint's pre/post rotations.
  const glm::dquat turned = glm::quat_cast(rotation * glm::dmat3(root));
  const Joint& joint = skeleton.joints[0];
  const glm::dquat euler_part = glm::inverse(glm::dquat(joint.pre_rotation)) * turned * glm::inverse(glm::dquat(joint.post_rotation));
  const glm::dvec3 angles = QuatToEuler(joint.rotation_order, euler_part);
  for (int a = 0; a < 3; ++a)
    if (const int e = idx[static_cast<int>(ChannelType::kEulerX) + a]; e >= 0) values[static_cast<std::size_t>(e)] = static_cast<float>(angles[a]);
}

void PointTargets(std::span<const Constraint> constraints, std::vector<BodyPoint>& points, std::vector<glm::dvec3>& targets) {
  points.clear();
  targets.clear();
  for (const Constraint& c : constraints)
    if (IsWorldPointTarget(c)) {
      points.push_back(c.a);
      targets.push_back(c.target);
    }
}

}  // namespace wavanim

// Analytic Jacobian of forward kinematics: how a model-space point attached
// to a joint moves with each channel value (docs/poser.md#jacobian).
//
// For an Euler channel of joint k with local rotation
//   R_k = Pre * R_a(t_a) R_b(t_b) R_c(t_c) * Post      (a, b, c: outermost first)
// the derivative with respect to t_b of a point p below k is
//   dp/dt_b = A (u x A^-1 (p - o_k)),   u = Pre R_a(t_a) e_b
// where A is the linear part of the parent's model matrix and o_k the joint's
// model-space origin (A is a rotation without scale, and then this is the
// familiar w x (p - o) with w = A u). For a translation channel on axis a:
// dp/dt = A e_a. Quaternion and scale channels are not DOFs of the poser:
// their columns are zero.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>
#include <glm/glm.hpp>

#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"

namespace wavanim {

class FkJacobian {
 public:
  explicit FkJacobian(const Skeleton& skeleton);

  // Evaluates the pose for channel values `values` (one per channel).
  void SetPose(std::span<const float> values);

  const std::vector<glm::dmat4>& model() const { return model_; }

  // Model-space position of `local_point` (metres, in the joint's frame).
  glm::dvec3 PointPosition(int joint, const glm::dvec3& local_point = glm::dvec3(0.0)) const;

  // 3 x channel_count Jacobian of PointPosition(joint, local_point).
  void PointJacobian(int joint, const glm::dvec3& local_point, Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> out) const;

 private:
  const Skeleton& skeleton_;
  std::vector<float> values_;
  std::vector<TransformT<double>> local_;
  std::vector<glm::dmat4> model_;
};

}  // namespace wavanim

// The poser's constraints (docs/poser.md#constraints). Each gives a residual
// vector and its Jacobian with respect to every channel of the skeleton.
// Units: 3D residuals in centimetres, screen residuals in pixels, directions
// as unit-vector differences.
#pragma once

#include <span>
#include <string>

#include <Eigen/Core>
#include <glm/glm.hpp>

#include "wavanim/ik/fk_jacobian.h"

namespace wavanim {

// A point on the character: a joint's origin plus an offset (metres) in its frame.
struct BodyPoint {
  int joint = 0;
  glm::dvec3 offset{0.0};
};

// The screen through which 2D constraints are seen, with glm::project's
// conventions: window = viewport.xy + viewport.zw * (ndc.xy + 1) / 2, ndc =
// clip.xyz / clip.w, clip = view_projection * (p, 1).
struct ScreenCamera {
  glm::dmat4 view_projection{1.0};
  glm::dvec4 viewport{0.0, 0.0, 1.0, 1.0};
};

enum class ConstraintType {
  kPoint,        // a reaches target (3D, or the pixel target.xy on screen)
  kDistance,     // |a - b| = distance (metres, or pixels on screen)
  kOrientation,  // the direction from a to b matches direction (3D, or direction.xy on screen)
  kFixed,        // a stays at target (3D): point with its own weight, for local control
  kLookAt,       // the joint of a's local `axis` points at target (3D)
  kDepth,        // a's depth through the camera (clip-space w: metres along the view axis
                 // of a perspective projection) is `distance` (screen): what pixels leave free
};
enum class ConstraintSpace { kWorld, kScreen };

struct Constraint {
  ConstraintType type = ConstraintType::kPoint;
  ConstraintSpace space = ConstraintSpace::kWorld;
  BodyPoint a, b;
  glm::dvec3 target{0.0};
  glm::dvec3 direction{0.0, 1.0, 0.0};
  glm::dvec3 axis{0.0, 0.0, 1.0};
  double distance = 0.0;
  double weight = 1.0;  // multiplies the type's weight in the energy
};

// A point or fixed constraint in 3D: a body point with a model-space target
// (its residual, in cm, is the point's miss).
inline bool IsWorldPointTarget(const Constraint& c) {
  return (c.type == ConstraintType::kPoint || c.type == ConstraintType::kFixed) && c.space == ConstraintSpace::kWorld;
}

// Residual size of a constraint (3, 2 or 1).
int ResidualCount(const Constraint& c);

// Empty if the constraint is usable with this skeleton (joints in range,
// finite values, non-zero directions, positive weight), else the problem.
std::string ValidateConstraint(const Constraint& c, int joint_count);

// Residual (ResidualCount rows) and, if `jacobian` is not null, its Jacobian
// (ResidualCount x channel_count) at the pose held by `fk`.
void EvaluateConstraint(const Constraint& c, const FkJacobian& fk, const ScreenCamera& camera,
                        Eigen::Ref<Eigen::VectorXd> residual, Eigen::MatrixXd* jacobian, Eigen::Matrix<double, 3, Eigen::Dynamic>& scratch_a,
                        Eigen::Matrix<double, 3, Eigen::Dynamic>& scratch_b);

// A model-space point's depth through the camera: clip-space w, for a
// perspective projection its distance (metres) along the view axis — what a
// depth constraint holds.
double CameraDepth(const ScreenCamera& camera, const glm::dvec3& p);

// Window coordinates of a model-space point, and d(window.xy)/d(point).
glm::dvec2 ProjectToScreen(const ScreenCamera& camera, const glm::dvec3& p, Eigen::Matrix<double, 2, 3>* derivative);

}  // namespace wavanim

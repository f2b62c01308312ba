#include "wavanim/ik/constraints.h"

#include <cmath>

namespace wavanim {

namespace {
constexpr double kCentimetres = 100.0;

bool Finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Eigen::Vector3d ToEigen(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
}  // namespace

int ResidualCount(const Constraint& c) {
  switch (c.type) {
    case ConstraintType::kDistance:
    case ConstraintType::kDepth: return 1;
    case ConstraintType::kPoint:
    case ConstraintType::kOrientation: return c.space == ConstraintSpace::kScreen ? 2 : 3;
    case ConstraintType::kFixed:
    case ConstraintType::kLookAt: return 3;
  }
  return 0;
}

std::string ValidateConstraint(const Constraint& c, int joint_count) {
  const bool uses_b = c.type == ConstraintType::kDistance || c.type == ConstraintType::kOrientation;
  if (c.a.joint < 0 || c.a.joint >= joint_count || (uses_b && (c.b.joint < 0 || c.b.joint >= joint_count)))
    return "constraint refers to a joint that does not exist";
  if (!Finite(c.a.offset) || !Finite(c.b.offset) || !Finite(c.target) || !Finite(c.direction) || !Finite(c.axis) ||
      !std::isfinite(c.distance) || !std::isfinite(c.weight))
    return "constraint has a non-finite value";
  if (!(c.weight > 0)) return "constraint weight must be positive";
  if (c.type == ConstraintType::kOrientation &&
      glm::length(c.space == ConstraintSpace::kScreen ? glm::dvec3(c.direction.x, c.direction.y, 0) : c.direction) < 1e-12)
    return "orientation constraint with a zero direction";
  if (c.type == ConstraintType::kLookAt && glm::length(c.axis) < 1e-12) return "look-at constraint with a zero axis";
  if (c.type == ConstraintType::kDistance && c.distance < 0) return "negative distance";
  if ((c.type == ConstraintType::kFixed || c.type == ConstraintType::kLookAt) && c.space == ConstraintSpace::kScreen)
    return "fixed and look-at constraints are 3D only";
  if (c.type == ConstraintType::kDepth && c.space != ConstraintSpace::kScreen) return "a depth constraint is through the camera (screen space)";
  if (c.type == ConstraintType::kDepth && !(c.distance > 0)) return "a depth constraint needs a positive depth";
  return {};
}

double CameraDepth(const ScreenCamera& camera, const glm::dvec3& p) { return (camera.view_projection * glm::dvec4(p, 1.0)).w; }

glm::dvec2 ProjectToScreen(const ScreenCamera& camera, const glm::dvec3& p, Eigen::Matrix<double, 2, 3>* derivative) {
  const glm::dvec4 clip = camera.view_projection * glm::dvec4(p, 1.0);
  const double w = clip.w;
  const glm::dvec2 scale(0.5 * camera.viewport[2], 0.5 * camera.viewport[3]);
  const glm::dvec2 window(camera.viewport[0] + scale.x * (clip.x / w + 1.0), camera.viewport[1] + scale.y * (clip.y / w + 1.0));
  if (derivative) {
    const glm::dmat4& m = camera.view_projection;  // m[column][row]
    for (int k = 0; k < 3; ++k) {
      (*derivative)(0, k) = scale.x * (m[k][0] * w - clip.x * m[k][3]) / (w * w);
      (*derivative)(1, k) = scale.y * (m[k][1] * w - clip.y * m[k][3]) / (w * w);
    }
  }
  return window;
}

void EvaluateConstraint(const Constraint& c, const FkJacobian& fk, const ScreenCamera& camera, Eigen::Ref<Eigen::VectorXd> r,
                        Eigen::MatrixXd* J, Eigen::Matrix<double, 3, Eigen::Dynamic>& ja, Eigen::Matrix<double, 3, Eigen::Dynamic>& jb) {
  const glm::dvec3 pa = fk.PointPosition(c.a.joint, c.a.offset);
  const bool screen = c.space == ConstraintSpace::kScreen;
  if (J) fk.PointJacobian(c.a.joint, c.a.offset, ja);
  switch (c.type) {
    case ConstraintType::kPoint:
    case ConstraintType::kFixed: {
      if (screen) {
        Eigen::Matrix<double, 2, 3> d;
        const glm::dvec2 w = ProjectToScreen(camera, pa, J ? &d : nullptr);
        r << w.x - c.target.x, w.y - c.target.y;
        if (J) J->noalias() = d * ja;
      } else {
        r = kCentimetres * ToEigen(pa - c.target);
        if (J) *J = kCentimetres * ja;
      }
      return;
    }
    case ConstraintType::kDistance: {
      const glm::dvec3 pb = fk.PointPosition(c.b.joint, c.b.offset);
      if (J) fk.PointJacobian(c.b.joint, c.b.offset, jb);
      if (screen) {
        Eigen::Matrix<double, 2, 3> da, db;
        const glm::dvec2 wa = ProjectToScreen(camera, pa, &da), wb = ProjectToScreen(camera, pb, &db);
        const Eigen::Vector2d u(wa.x - wb.x, wa.y - wb.y);
        const double len = std::max(u.norm(), 1e-12);
        r[0] = len - c.distance;
        if (J) J->noalias() = (u / len).transpose() * (da * ja - db * jb);
      } else {
        const Eigen::Vector3d u = ToEigen(pa - pb);
        const double len = std::max(u.norm(), 1e-12);
        r[0] = kCentimetres * (len - c.distance);
        if (J) J->noalias() = kCentimetres * (u / len).transpose() * (ja - jb);
      }
      return;
    }
    case ConstraintType::kOrientation: {
      const glm::dvec3 pb = fk.PointPosition(c.b.joint, c.b.offset);
      if (J) fk.PointJacobian(c.b.joint, c.b.offset, jb);
      if (screen) {
        Eigen::Matrix<double, 2, 3> da, db;
        const glm::dvec2 wa = ProjectToScreen(camera, pa, &da), wb = ProjectToScreen(camera, pb, &db);
        const Eigen::Vector2d u(wb.x - wa.x, wb.y - wa.y);
        const double len = std::max(u.norm(), 1e-12);
        const Eigen::Vector2d n = u / len, target = Eigen::Vector2d(c.direction.x, c.direction.y).normalized();
        r = n - target;
        if (J) J->noalias() = ((Eigen::Matrix2d::Identity() - n * n.transpose()) / len) * (db * jb - da * ja);
      } else {
        const Eigen::Vector3d u = ToEigen(pb - pa);
        const double len = std::max(u.norm(), 1e-12);
        const Eigen::Vector3d n = u / len;
        r = n - ToEigen(glm::normalize(c.direction));
        if (J) J->noalias() = ((Eigen::Matrix3d::Identity() - n * n.transpose()) / len) * (jb - ja);
      }
      return;
    }
    case ConstraintType::kDepth: {
      // w = row 3 of view_projection . (p, 1), so dw/dp = that row; residual in cm like a 3D miss.
      const glm::dmat4& m = camera.view_projection;  // m[column][row]
      r[0] = kCentimetres * (CameraDepth(camera, pa) - c.distance);
      if (J) J->noalias() = kCentimetres * Eigen::RowVector3d(m[0][3], m[1][3], m[2][3]) * ja;
      return;
    }
    case ConstraintType::kLookAt: {
      // The axis in model space is the point at `axis` minus the joint's origin
      // (frames without scale); the wanted direction is towards the target.
      const glm::dvec3 origin = fk.PointPosition(c.a.joint);
      const glm::dvec3 unit_axis = glm::normalize(c.axis);
      const Eigen::Vector3d axis_model = ToEigen(fk.PointPosition(c.a.joint, unit_axis) - origin);
      const Eigen::Vector3d to_target = ToEigen(c.target - origin);
      const double len = std::max(to_target.norm(), 1e-12);
      const Eigen::Vector3d n = to_target / len;
      r = axis_model - n;
      if (J) {
        fk.PointJacobian(c.a.joint, unit_axis, ja);
        fk.PointJacobian(c.a.joint, glm::dvec3(0.0), jb);
        // d(axis)/dq = J(axis point) - J(origin); d(n)/dq = -(I - n n^T)/len * J(origin)
        J->noalias() = (ja - jb) + ((Eigen::Matrix3d::Identity() - n * n.transpose()) / len) * jb;
      }
      return;
    }
  }
}

}  // namespace wavanim

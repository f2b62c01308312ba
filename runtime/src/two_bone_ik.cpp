#include "wavanim/runtime/two_bone_ik.h"

#include <algorithm>
#include <cmath>

namespace wavanim {

namespace {

// Rotation taking unit vector u onto unit vector v (shortest arc).
template <typename T>
glm::qua<T> Arc(const glm::vec<3, T>& u, const glm::vec<3, T>& v) {
  const T d = glm::dot(u, v);
  if (d < T(-0.999999)) {  // opposite: any perpendicular axis
    glm::vec<3, T> axis = glm::cross(glm::vec<3, T>(1, 0, 0), u);
    if (glm::dot(axis, axis) < T(1e-12)) axis = glm::cross(glm::vec<3, T>(0, 1, 0), u);
    return glm::angleAxis(T(3.14159265358979323846), glm::normalize(axis));
  }
  const glm::vec<3, T> c = glm::cross(u, v);
  return glm::normalize(glm::qua<T>(T(1) + d, c.x, c.y, c.z));
}

}  // namespace

template <typename T>
void TwoBoneIk(const TransformT<T>& parent, TransformT<T>* hip, TransformT<T>* knee, const TransformT<T>& foot,
               const glm::vec<3, T>& target) {
  using V = glm::vec<3, T>;
  using Q = glm::qua<T>;
  const Q g_hip = parent.rotation * hip->rotation;
  const V a = parent.translation + parent.rotation * (parent.scale * hip->translation);
  const Q g_knee = g_hip * knee->rotation;
  const V b = a + g_hip * knee->translation;
  const V c = b + g_knee * foot.translation;
  const T l1 = glm::length(b - a), l2 = glm::length(c - b);
  if (l1 < T(1e-9) || l2 < T(1e-9)) return;
  const T eps = T(1e-4) * (l1 + l2);
  const T want = std::clamp(glm::length(target - a), std::abs(l1 - l2) + eps, l1 + l2 - eps);

  // 1. Bend the knee in its plane.
  V normal = glm::cross(c - a, b - a);
  if (glm::dot(normal, normal) < T(1e-12) * l1 * l1 * l2 * l2) {  // straight leg: the knee's own x axis
    normal = glm::cross(c - a, g_knee * V(1, 0, 0));
    if (glm::dot(normal, normal) < T(1e-12) * l1 * l1 * l2 * l2) normal = glm::cross(c - a, g_knee * V(0, 0, 1));
  }
  normal = glm::normalize(normal);
  const T interior_now = std::acos(std::clamp(glm::dot(glm::normalize(a - b), glm::normalize(c - b)), T(-1), T(1)));
  const T interior_want = std::acos(std::clamp((l1 * l1 + l2 * l2 - want * want) / (T(2) * l1 * l2), T(-1), T(1)));
  // The sign that opens the knee is the one that moves c away from a when the interior angle grows.
  Q bend = glm::angleAxis(interior_want - interior_now, normal);
  V c1 = b + bend * (c - b);
  const Q other = glm::angleAxis(interior_now - interior_want, normal);
  const V c2 = b + other * (c - b);
  if (std::abs(glm::length(c2 - a) - want) < std::abs(glm::length(c1 - a) - want)) bend = other, c1 = c2;
  // Knee local: inv(g_hip) * bend * g_knee.
  knee->rotation = glm::normalize(glm::inverse(g_hip) * bend * g_knee);

  // 2. Swing the hip onto the target.
  const V from = c1 - a, to = target - a;
  if (glm::dot(to, to) < T(1e-18) || glm::dot(from, from) < T(1e-18)) return;
  const Q swing = Arc(glm::normalize(from), glm::normalize(to));
  hip->rotation = glm::normalize(glm::inverse(parent.rotation) * swing * g_hip);
}

template void TwoBoneIk<float>(const TransformT<float>&, TransformT<float>*, TransformT<float>*, const TransformT<float>&, const glm::vec3&);
template void TwoBoneIk<double>(const TransformT<double>&, TransformT<double>*, TransformT<double>*, const TransformT<double>&, const glm::dvec3&);

}  // namespace wavanim

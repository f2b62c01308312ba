#include "wavanim/runtime/rotation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wavanim {

namespace {
constexpr std::array<std::string_view, 6> kOrderNames = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

// Row-major 3x3 rotation matrix of a unit quaternion: m[row][col].
template <typename T>
std::array<std::array<T, 3>, 3> QuatToMatrix(const glm::qua<T>& q) {
  const T x = q.x, y = q.y, z = q.z, w = q.w;
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}
}  // namespace

RotationOrder RotationOrderFromAxes(int a, int b, int c) {
  for (int i = 0; i < 6; ++i) {
    if (RotationOrderAxes(static_cast<RotationOrder>(i)) == std::array<int, 3>{a, b, c}) return static_cast<RotationOrder>(i);
  }
  return RotationOrder::ZYX;  // not a permutation: callers validate before calling
}

std::string_view RotationOrderName(RotationOrder order) { return kOrderNames[static_cast<int>(order)]; }

std::optional<RotationOrder> ParseRotationOrder(std::string_view name) {
  for (int i = 0; i < 6; ++i) {
    if (kOrderNames[i].size() != name.size()) continue;
    bool same = true;
    for (size_t k = 0; k < name.size(); ++k) {
      const char c = static_cast<char>(name[k] >= 'a' && name[k] <= 'z' ? name[k] - 32 : name[k]);
      same = same && c == kOrderNames[i][k];
    }
    if (same) return static_cast<RotationOrder>(i);
  }
  return std::nullopt;
}

template <typename T>
glm::qua<T> AxisRotation(int axis, T angle) {
  const T h = angle * T(0.5);
  glm::qua<T> q(std::cos(h), T(0), T(0), T(0));
  q[axis] = std::sin(h);  // glm::qua indexes x, y, z, w
  return q;
}

template <typename T>
glm::qua<T> EulerToQuat(RotationOrder order, const glm::vec<3, T>& angles) {
  const auto ax = RotationOrderAxes(order);
  return AxisRotation<T>(ax[0], angles[ax[0]]) * AxisRotation<T>(ax[1], angles[ax[1]]) *
         AxisRotation<T>(ax[2], angles[ax[2]]);
}

// For R = Ri(a) * Rj(b) * Rk(c) with (i, j, k) the order's axes and s = +1 for
// an even permutation of (x, y, z), -1 for an odd one:
//   b = asin(s * R[i][k]),  a = atan2(-s * R[j][k], R[k][k]),  c = atan2(-s * R[i][j], R[i][i]).
// At gimbal lock (|R[i][k]| ~ 1) only a +- c is defined: c = 0, a = atan2(s * R[k][j], R[j][j]).
// m is row-major: m[row][column].
template <typename T>
glm::vec<3, T> DecomposeRowMajor(RotationOrder order, const std::array<std::array<T, 3>, 3>& m) {
  const auto ax = RotationOrderAxes(order);
  const int i = ax[0], j = ax[1], k = ax[2];
  const bool even = (j == (i + 1) % 3);
  const T s = even ? T(1) : T(-1);
  const T sb = std::clamp(s * m[i][k], T(-1), T(1));
  glm::vec<3, T> out(0);
  out[j] = std::asin(sb);
  if (std::abs(sb) < T(1) - T(64) * std::numeric_limits<T>::epsilon()) {
    out[i] = std::atan2(-s * m[j][k], m[k][k]);
    out[k] = std::atan2(-s * m[i][j], m[i][i]);
  } else {
    out[i] = std::atan2(s * m[k][j], m[j][j]);
    out[k] = T(0);
  }
  return out;
}

template <typename T>
glm::vec<3, T> QuatToEuler(RotationOrder order, const glm::qua<T>& q) {
  return DecomposeRowMajor(order, QuatToMatrix(glm::normalize(q)));
}

template <typename T>
glm::mat<3, 3, T> EulerToMatrix(RotationOrder order, const glm::vec<3, T>& angles) {
  return glm::mat3_cast(EulerToQuat<T>(order, angles));
}

template <typename T>
glm::vec<3, T> MatrixToEuler(RotationOrder order, const glm::mat<3, 3, T>& rotation) {
  std::array<std::array<T, 3>, 3> m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = rotation[c][r];
  return DecomposeRowMajor(order, m);
}

template <typename T>
T UnwrapAngle(T x, T reference) {
  const T two_pi = T(2) * std::numbers::pi_v<T>;
  return x + two_pi * std::round((reference - x) / two_pi);
}

template <typename T>
glm::vec<3, T> QuatToEulerNear(RotationOrder order, const glm::qua<T>& q, const glm::vec<3, T>& previous) {
  const auto ax = RotationOrderAxes(order);
  const glm::vec<3, T> first = QuatToEuler(order, q);
  // The same rotation: (a, b, c) ~ (a + pi, pi - b, c + pi).
  glm::vec<3, T> second = first;
  second[ax[0]] += std::numbers::pi_v<T>;
  second[ax[1]] = std::numbers::pi_v<T> - first[ax[1]];
  second[ax[2]] += std::numbers::pi_v<T>;
  glm::vec<3, T> best = first;
  T best_distance = std::numeric_limits<T>::max();
  for (const auto& candidate : {first, second}) {
    glm::vec<3, T> c;
    T distance = 0;
    for (int a = 0; a < 3; ++a) {
      c[a] = UnwrapAngle(candidate[a], previous[a]);
      distance += (c[a] - previous[a]) * (c[a] - previous[a]);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = c;
    }
  }
  return best;
}

#define WAVANIM_INSTANTIATE_ROTATION(T)                                                       \
  template glm::qua<T> AxisRotation<T>(int, T);                                               \
  template glm::qua<T> EulerToQuat<T>(RotationOrder, const glm::vec<3, T>&);                  \
  template glm::vec<3, T> QuatToEuler<T>(RotationOrder, const glm::qua<T>&);                  \
  template glm::vec<3, T> QuatToEulerNear<T>(RotationOrder, const glm::qua<T>&, const glm::vec<3, T>&); \
  template T UnwrapAngle<T>(T, T);                                                            \
  template glm::mat<3, 3, T> EulerToMatrix<T>(RotationOrder, const glm::vec<3, T>&);          \
  template glm::vec<3, T> MatrixToEuler<T>(RotationOrder, const glm::mat<3, 3, T>&);
WAVANIM_INSTANTIATE_ROTATION(float)
WAVANIM_INSTANTIATE_ROTATION(double)
#undef WAVANIM_INSTANTIATE_ROTATION

}  // namespace wavanim

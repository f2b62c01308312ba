// Euler angles <-> quaternions for the six Tait-Bryan rotation orders.
//
// Convention (docs/architecture.md#rotations): a RotationOrder names the axes
// in the order they appear in the matrix product, outermost first, which is
// also the order BVH lists its rotation channels. RotationOrder::ZYX means
//     R = Rz(az) * Ry(ay) * Rx(ax)
// i.e. a vector is rotated about X first, then Y, then Z (all about the
// parent's fixed axes). ASF writes the same rotation as "XYZ" (innermost first);
// the ASF importer translates.
//
// Angles are always passed as a vector indexed by axis (x, y, z), never by
// position in the order, so a joint with only some Euler channels simply leaves
// the others at zero.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace wavanim {

enum class RotationOrder : std::uint8_t { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

// Axis indices (0 = x, 1 = y, 2 = z) of an order, outermost first.
inline std::array<int, 3> RotationOrderAxes(RotationOrder order) {
  constexpr std::array<std::array<int, 3>, 6> kAxes = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  return kAxes[static_cast<int>(order)];
}
// The order whose axes (outermost first) are a, b, c; they must be a permutation of 0,1,2.
RotationOrder RotationOrderFromAxes(int a, int b, int c);
// "XYZ", "ZYX", ... (outermost first).
std::string_view RotationOrderName(RotationOrder order);
std::optional<RotationOrder> ParseRotationOrder(std::string_view name);

// Rotation about one principal axis by `angle` radians.
template <typename T>
glm::qua<T> AxisRotation(int axis, T angle);

// Euler angles (radians, indexed by axis) -> unit quaternion.
template <typename T>
glm::qua<T> EulerToQuat(RotationOrder order, const glm::vec<3, T>& angles);

// The same quaternion from the sines and cosines of the half angles (indexed
// by axis), without trigonometry: for the sampler, which computes them for
// many joints at once (sincos_batch.h). Inline: called once per joint in the
// sampler's hot loop, where a call returning a quaternion in two registers
// cost a store-forwarding stall per joint.
//
// With (i, j, k) the order's axes, s/c the half-angle sines and cosines
// (a, b, c for axes i, j, k) and sigma = +1 for an even permutation
// (e_i x e_j = sigma e_k), the product q_i(a) q_j(b) q_k(c) expands to
//   w = ca cb cc - sigma sa sb sc,      v_i = sa cb cc + sigma ca sb sc,
//   v_j = ca sb cc - sigma sa cb sc,    v_k = ca cb sc + sigma sa sb cc.
inline glm::quat EulerHalfAnglesToQuat(RotationOrder order, const float half_sin[3], const float half_cos[3]) {
  const auto ax = RotationOrderAxes(order);
  const int i = ax[0], j = ax[1], k = ax[2];
  const float sigma = j == (i + 1) % 3 ? 1.0f : -1.0f;
  const float sa = half_sin[i], ca = half_cos[i], sb = half_sin[j], cb = half_cos[j], sc = half_sin[k], cc = half_cos[k];
  const float cacb = ca * cb, sasb = sa * sb, sacb = sa * cb, casb = ca * sb;
  const float w = cacb * cc - sigma * sasb * sc;
  const float vi = sacb * cc + sigma * casb * sc, vj = casb * cc - sigma * sacb * sc, vk = cacb * sc + sigma * sasb * cc;
  // Each component chosen by value, not written through q[i]: stores at a
  // computed index followed by a whole-quaternion load stall store forwarding.
  auto pick = [&](int axis) { return axis == i ? vi : axis == j ? vj : vk; };
  return glm::quat(w, pick(0), pick(1), pick(2));
}

// Unit quaternion -> Euler angles (radians, indexed by axis). The middle angle
// lies in [-pi/2, pi/2]; at gimbal lock the innermost angle is set to zero.
template <typename T>
glm::vec<3, T> QuatToEuler(RotationOrder order, const glm::qua<T>& q);

// As QuatToEuler, then each angle shifted by a multiple of 2*pi (and the
// equivalent second solution considered) to be as close as possible to
// `previous`: for continuous (unwrapped) signals from quaternion tracks.
template <typename T>
glm::vec<3, T> QuatToEulerNear(RotationOrder order, const glm::qua<T>& q, const glm::vec<3, T>& previous);

// Euler angles <-> rotation matrices (column vectors, glm's m[column][row]).
template <typename T>
glm::mat<3, 3, T> EulerToMatrix(RotationOrder order, const glm::vec<3, T>& angles);
template <typename T>
glm::vec<3, T> MatrixToEuler(RotationOrder order, const glm::mat<3, 3, T>& rotation);

// x + 2*pi*k with k chosen so that the result is closest to `reference`.
template <typename T>
T UnwrapAngle(T x, T reference);

}  // namespace wavanim

// Euler <-> quaternion conversions for all six orders against an independent
// reference: products of the textbook elementary rotation matrices.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "test_support.h"
#include "wavanim/runtime/rotation.h"
#include "wavanim/runtime/sincos_batch.h"

namespace wavanim {
namespace {

glm::dmat3 Elementary(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  glm::dmat3 m(1.0);  // glm: m[column][row]
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  m[i][i] = c, m[j][i] = -s;
  m[i][j] = s, m[j][j] = c;
  return m;
}

glm::dmat3 Reference(RotationOrder order, const glm::dvec3& angles) {
  const auto ax = RotationOrderAxes(order);
  return Elementary(ax[0], angles[ax[0]]) * Elementary(ax[1], angles[ax[1]]) * Elementary(ax[2], angles[ax[2]]);
}

const RotationOrder kOrders[] = {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ,
                                 RotationOrder::YZX, RotationOrder::ZXY, RotationOrder::ZYX};

TEST(Rotation, ElementaryRotationIsRightHanded) {
  // Rz(90 deg) takes x to y.
  const glm::dvec3 v = Elementary(2, M_PI / 2) * glm::dvec3(1, 0, 0);
  EXPECT_NEAR(v.y, 1.0, 1e-12);
  const glm::dvec3 w = glm::mat3_cast(AxisRotation<double>(2, M_PI / 2)) * glm::dvec3(1, 0, 0);
  EXPECT_NEAR(w.y, 1.0, 1e-12);
}

TEST(Rotation, EulerToQuatMatchesMatrixProductForAllOrders) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (const RotationOrder order : kOrders) {
    for (int i = 0; i < 200; ++i) {
      const glm::dvec3 a(angle(rng), angle(rng), angle(rng));
      const glm::dmat3 expected = Reference(order, a);
      const glm::dmat3 actual = glm::mat3_cast(EulerToQuat<double>(order, a));
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) ASSERT_NEAR(actual[c][r], expected[c][r], 1e-12) << RotationOrderName(order);
    }
  }
}

TEST(Rotation, HalfAngleFormulaEqualsEulerToQuatForAllOrders) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> angle(-4.0f, 4.0f);
  for (const RotationOrder order : kOrders) {
    for (int i = 0; i < 200; ++i) {
      const glm::vec3 a(angle(rng), angle(rng), angle(rng));
      float s[3], c[3];
      for (int k = 0; k < 3; ++k) s[k] = std::sin(0.5f * a[k]), c[k] = std::cos(0.5f * a[k]);
      const glm::quat expected = EulerToQuat<float>(order, a), actual = EulerHalfAnglesToQuat(order, s, c);
      for (int k = 0; k < 4; ++k) ASSERT_NEAR(actual[k], expected[k], 1e-6f) << RotationOrderName(order) << " component " << k;
    }
  }
}

TEST(SinCosBatch, AgreesWithLibm) {
  // Dense over [-100, 100] (unwrapped angles of long clips), the quadrant
  // boundaries k pi/4 exactly, and a sparse check out to 10^4.
  std::vector<float> x;
  for (int i = -200000; i <= 200000; ++i) x.push_back(i * 5e-4f);
  for (int k = -400; k <= 400; ++k) x.push_back(static_cast<float>(k * M_PI / 4));
  const std::size_t dense = x.size();
  for (int i = -1000; i <= 1000; ++i) x.push_back(i * 10.0f + 0.123f);
  std::vector<float> s(x.size()), c(x.size());
  SinCosBatch(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double tolerance = i < dense ? 2e-7 : 2e-6;
    ASSERT_NEAR(s[i], std::sin(static_cast<double>(x[i])), tolerance) << "sin " << x[i];
    ASSERT_NEAR(c[i], std::cos(static_cast<double>(x[i])), tolerance) << "cos " << x[i];
  }
}

TEST(Rotation, QuatToEulerRoundTripsForAllOrders) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> middle(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (const RotationOrder order : kOrders) {
    const auto ax = RotationOrderAxes(order);
    for (int i = 0; i < 200; ++i) {
      glm::dvec3 a(angle(rng), angle(rng), angle(rng));
      a[ax[1]] = middle(rng);
      const glm::dvec3 back = QuatToEuler(order, EulerToQuat<double>(order, a));
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(back[k], a[k], 1e-9) << RotationOrderName(order);
    }
  }
}

TEST(Rotation, MatrixConversionsMatchTheReference) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> middle(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (const RotationOrder order : kOrders) {
    const auto ax = RotationOrderAxes(order);
    for (int i = 0; i < 100; ++i) {
      glm::dvec3 a(angle(rng), angle(rng), angle(rng));
      a[ax[1]] = middle(rng);
      const glm::dmat3 expected = Reference(order, a);
      const glm::dmat3 m = EulerToMatrix(order, a);
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) ASSERT_NEAR(m[c][r], expected[c][r], 1e-12);
      const glm::dvec3 back = MatrixToEuler(order, expected);
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(back[k], a[k], 1e-9) << RotationOrderName(order);
    }
  }
}

TEST(Rotation, QuatToEulerHandlesGimbalLock) {
  for (const RotationOrder order : kOrders) {
    const auto ax = RotationOrderAxes(order);
    for (const double b : {M_PI / 2, -M_PI / 2}) {
      glm::dvec3 a(0.0);
      a[ax[0]] = 0.4, a[ax[1]] = b, a[ax[2]] = -0.3;
      const glm::dquat q = EulerToQuat<double>(order, a);
      const glm::dquat back = EulerToQuat<double>(order, QuatToEuler(order, q));
      EXPECT_NEAR(std::abs(glm::dot(q, back)), 1.0, 1e-7) << RotationOrderName(order);
    }
  }
}

TEST(Rotation, QuatToEulerNearIsContinuousAcrossPi) {
  // A yaw that turns through +-180 degrees stays continuous (unwrapped).
  glm::dvec3 previous(0.0);
  for (int i = 0; i <= 400; ++i) {
    const double yaw = i * 0.02;  // 0 .. 8 rad
    const glm::dvec3 a(0.1, yaw, 0.05);
    const glm::dvec3 e = QuatToEulerNear(RotationOrder::ZYX, EulerToQuat<double>(RotationOrder::ZYX, a), previous);
    if (i > 0) {
      EXPECT_LT(glm::length(e - previous), 0.1) << i;
    }
    previous = e;
  }
  EXPECT_NEAR(previous.y, 8.0, 1e-9);
}

TEST(Rotation, OrderNamesParse) {
  for (const RotationOrder order : kOrders) EXPECT_EQ(ParseRotationOrder(RotationOrderName(order)), order);
  EXPECT_EQ(ParseRotationOrder("zyx"), RotationOrder::ZYX);
  EXPECT_FALSE(ParseRotationOrder("XXY").has_value());
  EXPECT_EQ(RotationOrderFromAxes(2, 1, 0), RotationOrder::ZYX);
}

}  // namespace
}  // namespace wavanim

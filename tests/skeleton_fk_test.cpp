// Skeleton invariants and forward kinematics against hand-computed chains.
#include <gtest/gtest.h>

#include <numbers>

#include "test_support.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {
namespace {

constexpr double kPi = std::numbers::pi;

// root -> a (offset 1 m along x) -> b (offset 1 m along x); each joint has a Z rotation channel.
Clip ThreeJointChain(float root_z, float a_z, float b_z) {
  auto s = std::make_shared<Skeleton>();
  s->joints = {{"root", -1, {}, RotationOrder::ZYX, {1, 0, 0, 0}, {1, 0, 0, 0}},
               {"a", 0, {}, RotationOrder::ZYX, {1, 0, 0, 0}, {1, 0, 0, 0}},
               {"b", 1, {}, RotationOrder::ZYX, {1, 0, 0, 0}, {1, 0, 0, 0}}};
  s->joints[1].rest.translation = {1, 0, 0};
  s->joints[2].rest.translation = {1, 0, 0};
  s->end_sites.push_back({2, {0.5f, 0, 0}});
  for (int j = 0; j < 3; ++j) s->channels.push_back({j, ChannelType::kEulerZ});
  s->channels.push_back({0, ChannelType::kTranslationY});
  EXPECT_EQ(s->Finalize(), "");
  Clip clip;
  clip.skeleton = s;
  clip.Allocate(1);
  clip.channel(0)[0] = root_z;
  clip.channel(1)[0] = a_z;
  clip.channel(2)[0] = b_z;
  clip.channel(3)[0] = 2.0f;  // root lifted 2 m
  return clip;
}

TEST(ForwardKinematics, PlanarChainMatchesHandComputation) {
  // root rotated 90 deg: a at (0, 1) + lift; a rotated -90 deg: b at (1, 1) + lift.
  const Clip clip = ThreeJointChain(static_cast<float>(kPi / 2), static_cast<float>(-kPi / 2), 0.3f);
  const auto m = testing::ModelMatrices(clip, 0);
  EXPECT_NEAR(m[0][3].y, 2.0, 1e-6);
  EXPECT_NEAR(m[1][3].x, 0.0, 1e-6);
  EXPECT_NEAR(m[1][3].y, 3.0, 1e-6);
  EXPECT_NEAR(m[2][3].x, 1.0, 1e-6);
  EXPECT_NEAR(m[2][3].y, 3.0, 1e-6);
  // b's own rotation turns its x axis by 0.3 rad (the parents' rotations cancel).
  EXPECT_NEAR(m[2][0].x, std::cos(0.3), 1e-6);
  EXPECT_NEAR(m[2][0].y, std::sin(0.3), 1e-6);
}

TEST(ForwardKinematics, WholeClipPositionsMatchPerFrame) {
  Clip clip = ThreeJointChain(0.1f, 0.2f, 0.3f);
  clip.Allocate(3);
  for (int f = 0; f < 3; ++f) clip.channel(1)[f] = 0.5f * static_cast<float>(f);
  const auto all = ComputeClipJointPositions(clip);
  ASSERT_EQ(all.size(), 9u);
  for (int f = 0; f < 3; ++f) {
    const auto m = testing::ModelMatrices(clip, f);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(all[f * 3 + j], glm::dvec3(m[j][3])) << f;
  }
  EXPECT_NEAR(all[2 * 3 + 2].x, std::cos(1.0) + 1.0, 1e-6);  // joint b at frame 2: a rotated by 1 rad
}

TEST(ForwardKinematics, PrePostRotationsConjugate) {
  // pre = C, post = C^-1 with C = 90 deg about y: an Euler z rotation then acts about the -x... axis C z.
  auto s = std::make_shared<Skeleton>();
  Joint j;
  j.name = "j";
  j.pre_rotation = glm::quat(glm::dquat(std::cos(kPi / 4), 0, std::sin(kPi / 4), 0));
  j.post_rotation = glm::inverse(j.pre_rotation);
  s->joints.push_back(j);
  s->channels.push_back({0, ChannelType::kEulerZ});
  ASSERT_EQ(s->Finalize(), "");
  const float values[1] = {static_cast<float>(kPi / 2)};
  std::vector<TransformT<double>> local(1);
  ComputeLocalPose<double>(*s, values, 1, local);
  // C maps z to x, so the rotation is 90 deg about x: y -> z.
  const glm::dvec3 y = local[0].rotation * glm::dvec3(0, 1, 0);
  EXPECT_NEAR(y.z, 1.0, 1e-6);
}

TEST(Skeleton, FinalizeRejectsBrokenLayouts) {
  Skeleton s;
  s.joints = {{"a", -1, {}, {}, {1, 0, 0, 0}, {1, 0, 0, 0}}, {"a", 0, {}, {}, {1, 0, 0, 0}, {1, 0, 0, 0}}};
  EXPECT_NE(s.Finalize().find("duplicate"), std::string::npos);
  s.joints[1].name = "b";
  s.joints[1].parent = 1;
  EXPECT_NE(s.Finalize().find("parent"), std::string::npos);
  s.joints[1].parent = 0;
  EXPECT_EQ(s.Finalize(), "");
  s.channels = {{1, ChannelType::kEulerX}, {1, ChannelType::kEulerX}};
  EXPECT_NE(s.Finalize().find("two rx"), std::string::npos);
  s.channels = {{1, ChannelType::kQuaternionX}};
  EXPECT_NE(s.Finalize().find("incomplete quaternion"), std::string::npos);
  s.channels = {{5, ChannelType::kEulerX}};
  EXPECT_NE(s.Finalize().find("invalid joint"), std::string::npos);
}

TEST(Skeleton, BoneLengthsSumChildrenAndEndSites) {
  const Clip clip = ThreeJointChain(0, 0, 0);
  const auto l = clip.skeleton->BoneLengths();
  ASSERT_EQ(l.size(), 3u);
  EXPECT_DOUBLE_EQ(l[0], 1.0);
  EXPECT_DOUBLE_EQ(l[1], 1.0);
  EXPECT_DOUBLE_EQ(l[2], 0.5);
}

TEST(Skeleton, LayoutHashSeesLayoutNotLengths) {
  const Clip a = ThreeJointChain(0, 0, 0);
  Skeleton b = *a.skeleton;
  b.joints[1].rest.translation = {2, 0, 0};
  EXPECT_EQ(a.skeleton->LayoutHash(), b.LayoutHash());
  b.joints[1].rotation_order = RotationOrder::XYZ;
  EXPECT_NE(a.skeleton->LayoutHash(), b.LayoutHash());
}

TEST(Clip, ValidateRejectsNonFiniteSamples) {
  Clip clip = ThreeJointChain(0, 0, 0);
  EXPECT_EQ(clip.Validate(), "");
  clip.channel(1)[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(clip.Validate().find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace wavanim

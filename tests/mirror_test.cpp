// Mirror images of clips (docs/pose_prior.md#mirror): pairs by name, the
// plane, mirrored joint positions, involution, and refusals.
#include <gtest/gtest.h>

#include <memory>

#include "wavanim/base/error.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/ik/fk_jacobian.h"
#include "wavanim/pose_prior/mirror.h"

namespace wavanim {
namespace {

glm::dvec3 Reflect(const glm::dvec3& p, const SkeletonMirror& m) { return p - 2.0 * glm::dot(p - m.centre, m.normal) * m.normal; }

TEST(Mirror, PairsJointsByNameAndFindsTheLateralPlane) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 2});
  const Skeleton& s = *walk.clip.skeleton;
  const SkeletonMirror m = FindSkeletonMirror(s);
  EXPECT_EQ(m.partner[s.FindJoint("LeftHand")], s.FindJoint("RightHand"));
  EXPECT_EQ(m.partner[s.FindJoint("RightUpLeg")], s.FindJoint("LeftUpLeg"));
  EXPECT_EQ(m.partner[s.FindJoint("LHipJoint")], s.FindJoint("RHipJoint"));
  EXPECT_EQ(m.partner[s.FindJoint("LowerBack")], s.FindJoint("LowerBack"));  // "L" + "owerBack": no partner
  EXPECT_EQ(m.partner[0], 0);
  // The walk's skeleton is symmetric about x = 0 (left is +x).
  EXPECT_NEAR(m.normal.x, 1.0, 1e-9);
}

// Every joint of the mirrored clip stands where its partner's reflection
// does, at every frame; mirroring twice gives back the original positions.
TEST(Mirror, MirroredJointsAreTheReflectionsOfTheirPartners) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 240});
  const Skeleton& s = *walk.clip.skeleton;
  const SkeletonMirror m = FindSkeletonMirror(s);
  const Clip mirrored = MirrorClip(walk.clip, m);
  const Clip twice = MirrorClip(mirrored, m);
  ASSERT_EQ(mirrored.Validate(), "");
  FkJacobian original(s), image(s), back(s);
  double worst = 0.0, worst_back = 0.0;
  for (int f = 0; f < walk.clip.frame_count; f += 7) {
    original.SetPose(walk.clip.FrameValues(f));
    image.SetPose(mirrored.FrameValues(f));
    back.SetPose(twice.FrameValues(f));
    for (int j = 0; j < s.joint_count(); ++j) {
      worst = std::max(worst, glm::length(image.PointPosition(m.partner[j]) - Reflect(original.PointPosition(j), m)));
      worst_back = std::max(worst_back, glm::length(back.PointPosition(j) - original.PointPosition(j)));
      // The joints' frames too: a point off the joint, o in j's frame, lands
      // at S o in the partner's (S R S)(S o) = S (R o).
      const glm::dvec3 o(0.05, 0.02, -0.03), so = o - 2.0 * glm::dot(o, m.normal) * m.normal;
      worst = std::max(worst, glm::length(image.PointPosition(m.partner[j], so) - Reflect(original.PointPosition(j, o), m)));
    }
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(worst_back, 1e-5);
  // Not the identity: a walk swings its arms, so the image differs.
  double moved = 0.0;
  for (std::size_t i = 0; i < walk.clip.samples.size(); ++i) moved = std::max(moved, double(std::abs(mirrored.samples[i] - walk.clip.samples[i])));
  EXPECT_GT(moved, 0.1);
}

TEST(Mirror, RefusesSkeletonsThatAreNotSymmetric) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 2});
  auto lopsided = std::make_shared<Skeleton>(*walk.clip.skeleton);
  lopsided->joints[lopsided->FindJoint("LeftUpLeg")].rest.translation += glm::vec3(0.0f, 0.3f, 0.0f);
  ASSERT_EQ(lopsided->Finalize(), "");
  EXPECT_THROW(FindSkeletonMirror(*lopsided), Error);
  auto unnamed = std::make_shared<Skeleton>(*walk.clip.skeleton);
  for (Joint& j : unnamed->joints) j.name = "j" + std::to_string(&j - unnamed->joints.data());
  ASSERT_EQ(unnamed->Finalize(), "");
  EXPECT_THROW(FindSkeletonMirror(*unnamed), Error);
}

}  // namespace
}  // namespace wavanim

// The analytic FK Jacobian against central finite differences, on the
// synthetic walk (BVH-style Euler joints) and on an ASF-style joint with
// axis pre/post rotations.
#include <gtest/gtest.h>

#include "test_support.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/ik/fk_jacobian.h"

namespace wavanim {
namespace {

void CheckAgainstFiniteDifferences(const Clip& clip, int frame, int joint, const glm::dvec3& point) {
  const Skeleton& s = *clip.skeleton;
  const std::vector<float> values = clip.FrameValues(frame);
  FkJacobian fk(s);
  fk.SetPose(values);
  Eigen::Matrix<double, 3, Eigen::Dynamic> j(3, s.channel_count());
  fk.PointJacobian(joint, point, j);
  const float h = 1e-3f;
  for (int c = 0; c < s.channel_count(); ++c) {
    std::vector<float> plus = values, minus = values;
    plus[c] += h;
    minus[c] -= h;
    FkJacobian a(s), b(s);
    a.SetPose(plus);
    b.SetPose(minus);
    const double step = double(plus[c]) - double(minus[c]);
    const glm::dvec3 numeric = (a.PointPosition(joint, point) - b.PointPosition(joint, point)) / step;
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(j(r, c), numeric[r], 2e-5) << "channel " << c << " row " << r;
  }
}

TEST(FkJacobian, MatchesFiniteDifferencesOnTheWalk) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 30});
  const Skeleton& s = *walk.clip.skeleton;
  for (const char* name : {"LeftToeBase", "RightHand", "Head", "Hips"})
    CheckAgainstFiniteDifferences(walk.clip, 17, s.FindJoint(name), glm::dvec3(0.02, -0.01, 0.03));
}

TEST(FkJacobian, MatchesFiniteDifferencesWithAxisFrames) {
  auto s = std::make_shared<Skeleton>();
  Joint root, a, b;
  root.name = "root";
  a.name = "a";
  a.parent = 0;
  a.rest.translation = {0.0f, 0.3f, 0.1f};
  a.pre_rotation = glm::normalize(glm::quat(0.9f, 0.2f, -0.3f, 0.1f));
  a.post_rotation = glm::inverse(a.pre_rotation);
  a.rotation_order = RotationOrder::YZX;
  b.name = "b";
  b.parent = 1;
  b.rest.translation = {0.4f, 0.0f, 0.0f};
  s->joints = {root, a, b};
  s->channels = {{0, ChannelType::kTranslationX}, {0, ChannelType::kEulerZ}, {0, ChannelType::kEulerX},
                 {1, ChannelType::kEulerX}, {1, ChannelType::kEulerZ}, {2, ChannelType::kEulerY}};
  ASSERT_EQ(s->Finalize(), "");
  Clip clip;
  clip.skeleton = s;
  clip.Allocate(1);
  const float v[] = {0.5f, 0.7f, -0.4f, 1.1f, 0.3f, -0.8f};
  for (int c = 0; c < 6; ++c) clip.channel(c)[0] = v[c];
  CheckAgainstFiniteDifferences(clip, 0, 2, glm::dvec3(0.1, 0.2, 0.0));
}

}  // namespace
}  // namespace wavanim

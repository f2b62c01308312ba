// Pose vectors from clips: layout, subsampling, continuity, limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/pose_prior/pose_set.h"

namespace wavanim {
namespace {

TEST(PoseSet, LayoutIsEveryNonRootEulerChannel) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 10});
  const PoseLayout layout = PoseLayout::FromSkeleton(*walk.clip.skeleton);
  EXPECT_EQ(layout.size(), 30 * 3);  // 30 non-root joints x 3 Euler channels; root excluded
  EXPECT_EQ(layout.DofName(0), "LHipJoint.rz");
}

TEST(PoseSet, SubsamplesToThePoseRate) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 121});  // 1 s at 120 Hz
  const PoseSet set = ExtractPoses({&walk.clip});
  EXPECT_EQ(set.poses.cols(), 31);  // 0, 4, 8, ..., 120
  const int c = set.layout.dofs()[5].channel;
  EXPECT_FLOAT_EQ(static_cast<float>(set.poses(5, 3)), walk.clip.value(c, 12));
}

TEST(PoseSet, AnglesAreContinuousAcrossPi) {
  // A joint angle that turns through +-pi (stored wrapped) is unwrapped.
  ImportedClip walk = MakeSyntheticWalk({.frames = 240});
  const PoseLayout layout = PoseLayout::FromSkeleton(*walk.clip.skeleton);
  const int c = layout.dofs()[10].channel;
  for (int f = 0; f < 240; ++f) {
    const double angle = 2.5 + f * 0.01;  // 2.5 .. 4.9 rad
    walk.clip.channel(c)[f] = static_cast<float>(std::remainder(angle, 2 * std::numbers::pi));
  }
  PoseSetOptions options;
  options.sample_rate = 120;
  const PoseSet set = ExtractPoses({&walk.clip}, options);
  for (Eigen::Index j = 1; j < set.poses.cols(); ++j) EXPECT_LT(std::abs(set.poses(10, j) - set.poses(10, j - 1)), 0.02);
}

TEST(PoseSet, UnmeasuredJointsBecomePatterns) {
  const ImportedClip a = MakeSyntheticWalk({.frames = 121}), b = MakeSyntheticWalk({.frames = 61});
  const int joints = a.clip.skeleton->joint_count();
  std::vector<bool> without_head(static_cast<std::size_t>(joints), true);
  without_head[static_cast<std::size_t>(a.clip.skeleton->FindJoint("Head"))] = false;
  const PoseSet set = ExtractPoses({&a.clip, &b.clip, &a.clip}, {{}, without_head, without_head});
  ASSERT_FALSE(set.measured.complete());
  ASSERT_EQ(set.measured.patterns.size(), 2u);  // the complete one and the headless one
  ASSERT_EQ(set.measured.pattern_of_pose.size(), static_cast<std::size_t>(set.poses.cols()));
  for (Eigen::Index j = 0; j < set.poses.cols(); ++j)
    for (int i = 0; i < set.layout.size(); ++i)
      EXPECT_EQ(set.measured.Measured(j, i), set.clip_of_pose[static_cast<std::size_t>(j)] == 0 || set.layout.dofs()[i].joint != "Head") << j << " " << i;
  const auto groups = GroupByPattern(set.measured, set.layout.size(), set.poses.cols());
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[1].unmeasured.size(), 3u);  // the head's three Euler DOFs
  EXPECT_EQ(groups[0].poses.size() + groups[1].poses.size(), static_cast<std::size_t>(set.poses.cols()));
  // Every clip measuring every joint: no record. A DOF measured nowhere: kept
  // (a held-out set), refused for training.
  EXPECT_TRUE(ExtractPoses({&a.clip}, {std::vector<bool>(static_cast<std::size_t>(joints), true)}).measured.complete());
  EXPECT_NO_THROW(RequireEveryDofMeasured(set));
  const PoseSet headless = ExtractPoses({&b.clip}, {without_head});
  try {
    RequireEveryDofMeasured(headless);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Head"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ExtractPoses({&a.clip, &b.clip}, {without_head}), Error);  // one mask for two clips
}

TEST(PoseSet, CapPosesPerGroupThinsEachGroupEvenly) {
  const ImportedClip a = MakeSyntheticWalk({.frames = 1200}), b = MakeSyntheticWalk({.frames = 120});
  const PoseSet set = ExtractPoses({&a.clip, &b.clip, &a.clip});  // 300 + 30 + 300 poses
  const PoseSet capped = CapPosesPerGroup(set, {0, 1, 0}, 100);    // clips 0 and 2: one subject
  int first = 0, second = 0;
  for (const int c : capped.clip_of_pose) (c == 1 ? second : first) += 1;
  EXPECT_EQ(first, 100);
  EXPECT_EQ(second, 30);  // under the cap: every pose
  // Evenly: the kept poses of the big group come from both of its clips.
  EXPECT_GT(std::count(capped.clip_of_pose.begin(), capped.clip_of_pose.end(), 2), 40);
  EXPECT_EQ(CapPosesPerGroup(set, {0, 1, 0}, 0).poses.cols(), set.poses.cols());
}

TEST(PoseSet, LimitsComeFromChannelsOrPercentiles) {
  ImportedClip walk = MakeSyntheticWalk({.frames = 600});
  auto skeleton = std::make_shared<Skeleton>(*walk.clip.skeleton);
  skeleton->channels[3 + 3].has_limits = true;  // the first non-root Euler channel
  skeleton->channels[3 + 3].lower = -1.0f;
  skeleton->channels[3 + 3].upper = 2.0f;
  ASSERT_EQ(skeleton->Finalize(), "");
  walk.clip.skeleton = skeleton;
  const PoseSet set = ExtractPoses({&walk.clip});
  const auto limits = DofLimits(set, 0.0);
  EXPECT_EQ(limits[0].first, -1.0);
  EXPECT_EQ(limits[0].second, 2.0);
  EXPECT_DOUBLE_EQ(limits[10].first, set.poses.row(10).minCoeff());
  EXPECT_DOUBLE_EQ(limits[10].second, set.poses.row(10).maxCoeff());
}

TEST(PoseSet, DifferentLayoutsAreRefused) {
  const ImportedClip a = MakeSyntheticWalk({.frames = 10});
  ImportedClip b = MakeSyntheticWalk({.frames = 10});
  auto skeleton = std::make_shared<Skeleton>(*b.clip.skeleton);
  skeleton->joints[5].name = "Renamed";
  ASSERT_EQ(skeleton->Finalize(), "");
  b.clip.skeleton = skeleton;
  EXPECT_THROW(ExtractPoses({&a.clip, &b.clip}), Error);
}

}  // namespace
}  // namespace wavanim

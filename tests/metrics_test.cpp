// The error metrics against analytic values.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"

namespace wavanim {
namespace {

int Channel(const Clip& clip, const char* joint, ChannelType type) {
  return clip.skeleton->joint_channels(clip.skeleton->FindJoint(joint))[static_cast<int>(type)];
}

TEST(Metrics, IdenticalClipsHaveZeroError) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 50});
  const ErrorReport r = MeasureError(walk.clip, walk.clip);
  EXPECT_EQ(r.positional_distortion_cm, 0.0);
  EXPECT_EQ(r.max_joint_error_cm, 0.0);
  EXPECT_EQ(r.max_virtual_vertex_error_cm, 0.0);
}

TEST(Metrics, RootTranslationOffsetIsSeenEverywhere) {
  // Moving the root by 1 cm moves every joint and every virtual vertex by 1 cm:
  // e_p = sqrt(sum_j l_j/L * 1) = 1, e_max = 1, vv = 1.
  const ImportedClip walk = MakeSyntheticWalk({.frames = 40});
  Clip moved = walk.clip;
  for (float& v : moved.channel(Channel(moved, "Hips", ChannelType::kTranslationY))) v += 0.01f;
  const ErrorReport r = MeasureError(walk.clip, moved);
  EXPECT_NEAR(r.positional_distortion_cm, 1.0, 1e-4);
  EXPECT_NEAR(r.max_joint_error_cm, 1.0, 1e-4);
  EXPECT_NEAR(r.max_virtual_vertex_error_cm, 1.0, 1e-4);
}

TEST(Metrics, SingleJointRotationMatchesGeometry) {
  // Adding a to the knee's innermost (X) Euler angle rotates what is below it
  // about the knee's local x axis: the foot, at offset p (perpendicular to x),
  // moves by 2 |p| sin(a/2); the knee's virtual vertex on x stays, the other
  // two move by 2 d sin(a/2); nothing outside the left leg moves.
  const ImportedClip walk = MakeSyntheticWalk({.frames = 1});
  Clip rotated = walk.clip;
  const int c = Channel(rotated, "LeftLeg", ChannelType::kEulerX);
  rotated.channel(c)[0] += 0.01f;
  const double applied = double(rotated.channel(c)[0]) - walk.clip.channel(c)[0];
  const ErrorReport r = MeasureError(walk.clip, rotated);
  const Skeleton& s = *walk.clip.skeleton;
  const int knee = s.FindJoint("LeftLeg"), foot = s.FindJoint("LeftFoot");
  const double p = glm::length(glm::dvec3(s.joints[foot].rest.translation));
  EXPECT_NEAR(r.per_joint_max_joint_error_cm[foot], 100 * 2 * p * std::sin(applied / 2), 1e-5);
  EXPECT_NEAR(r.per_joint_max_joint_error_cm[knee], 0.0, 1e-9);
  EXPECT_NEAR(r.per_joint_max_virtual_vertex_error_cm[knee], 2 * 3.0 * std::sin(applied / 2), 1e-5);
  EXPECT_EQ(r.per_joint_max_joint_error_cm[s.FindJoint("RightFoot")], 0.0);
  EXPECT_EQ(r.per_joint_max_joint_error_cm[s.FindJoint("LeftHand")], 0.0);
}

TEST(Metrics, PositionalDistortionWeightsByBoneLength) {
  // Only the joints below the left forearm move, by known amounts: e_p^2 is
  // the l_j / L weighted mean of their squared errors.
  const ImportedClip walk = MakeSyntheticWalk({.frames = 1});
  Clip rotated = walk.clip;
  rotated.channel(Channel(rotated, "LeftForeArm", ChannelType::kEulerX))[0] += 0.05f;
  const ErrorReport r = MeasureError(walk.clip, rotated);
  const auto lengths = walk.clip.skeleton->BoneLengths();
  double total = 0, sum = 0;
  for (double l : lengths) total += l;
  for (int j = 0; j < r.joints; ++j) sum += lengths[j] / total * r.per_joint_max_joint_error_cm[j] * r.per_joint_max_joint_error_cm[j];
  EXPECT_NEAR(r.positional_distortion_cm, std::sqrt(sum), 1e-9);
  EXPECT_GT(r.positional_distortion_cm, 0.0);
}

TEST(Metrics, ShellDistanceScalesVirtualVertexError) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 1});
  Clip rotated = walk.clip;
  rotated.channel(Channel(rotated, "Head", ChannelType::kEulerX))[0] += 0.02f;
  ErrorMetricsOptions options;
  options.shell_distance_cm = 3;
  const double at3 = MeasureError(walk.clip, rotated, options).per_joint_max_virtual_vertex_error_cm[walk.clip.skeleton->FindJoint("Head")];
  options.shell_distance_cm = 6;
  const double at6 = MeasureError(walk.clip, rotated, options).per_joint_max_virtual_vertex_error_cm[walk.clip.skeleton->FindJoint("Head")];
  EXPECT_NEAR(at6, 2 * at3, 1e-9);
}

TEST(Metrics, MismatchedClipsAreRejected) {
  const ImportedClip a = MakeSyntheticWalk({.frames = 10});
  const ImportedClip b = MakeSyntheticWalk({.frames = 11});
  EXPECT_THROW(MeasureError(a.clip, b.clip), Error);
}

}  // namespace
}  // namespace wavanim

namespace wavanim {
namespace {

void ExpectSameReport(const ErrorReport& a, const ErrorReport& b, const char* what) {
  EXPECT_EQ(a.positional_distortion_cm, b.positional_distortion_cm) << what;
  EXPECT_EQ(a.max_joint_error_cm, b.max_joint_error_cm) << what;
  EXPECT_EQ(a.max_joint_error_joint, b.max_joint_error_joint) << what;
  EXPECT_EQ(a.max_joint_error_frame, b.max_joint_error_frame) << what;
  EXPECT_EQ(a.max_virtual_vertex_error_cm, b.max_virtual_vertex_error_cm) << what;
  EXPECT_EQ(a.max_virtual_vertex_error_joint, b.max_virtual_vertex_error_joint) << what;
  EXPECT_EQ(a.max_virtual_vertex_error_frame, b.max_virtual_vertex_error_frame) << what;
  EXPECT_EQ(a.per_joint_max_joint_error_cm, b.per_joint_max_joint_error_cm) << what;
  EXPECT_EQ(a.per_joint_max_virtual_vertex_error_cm, b.per_joint_max_virtual_vertex_error_cm) << what;
  EXPECT_EQ(a.per_frame_max_joint_error_cm, b.per_frame_max_joint_error_cm) << what;
  EXPECT_EQ(a.per_frame_max_virtual_vertex_error_cm, b.per_frame_max_virtual_vertex_error_cm) << what;
}

// A search's sequence: candidates that each change one channel of the kept
// clip, some accepted. Every incremental report equals the full one, bit for bit.
TEST(Metrics, IncrementalMeasurementEqualsTheFullOne) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 60});
  const ErrorMeasurer measurer(walk.clip);
  Clip current = walk.clip;
  for (float& v : current.samples) v += 0.001f;  // a decode with some error everywhere
  ErrorMeasurer::Kept kept;
  ExpectSameReport(measurer.Measure(current, &kept), measurer.Measure(current), "first");
  const int channels = current.skeleton->channel_count();
  for (int step = 0; step < 12; ++step) {
    Clip candidate = current;
    const int c = (step * 7 + 3) % channels;
    for (int f = 0; f < candidate.frame_count; ++f) candidate.channel(c)[f] += 0.01f * static_cast<float>((f % 5) - 2);
    ExpectSameReport(measurer.Measure(candidate, &kept), measurer.Measure(candidate), "candidate");
    if (step % 3 != 1) {  // accepted: the candidate becomes the kept clip
      kept.Accept();
      current = candidate;
    }
  }
  // Unchanged from the kept clip: the kept clip's report.
  ExpectSameReport(measurer.Measure(current, &kept), measurer.Measure(current), "unchanged");
}

}  // namespace
}  // namespace wavanim

// Retargeting (bake/retarget.h) checked against CMU's own conversions of the
// same trials: the Motionbuilder-friendly BVH (cmu/mb2010) and the
// Daz-friendly BVH (cmu/daz, retargeted by cgspeed onto one Daz figure)
// played on the subject's ASF skeleton should give back the AMC clip.
// BVH frame k+1 = AMC frame k (frame 0 is an added T-pose).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "test_support.h"
#include "wavanim/bake/import/asf_amc.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/retarget.h"

namespace wavanim {
namespace {

struct Agreement {
  double worst_rotation_deg = 0.0;  // over `rotation_joints`
  double mean_position_cm = 0.0;    // over every ASF joint, root-relative (root at the AMC's)
  double worst_position_cm = 0.0;
  std::string worst_at;             // "joint frame f" (AMC frame)
};

// The retargeted clip against the AMC: rotations of the joints named in
// `rotation_joints`, positions of every joint relative to the root.
Agreement Agree(const Clip& retargeted, const Clip& amc, int frame_offset, const std::vector<std::string>& rotation_joints) {
  const Skeleton& s = *amc.skeleton;
  Agreement a;
  double sum = 0.0;
  long count = 0;
  for (int f = 0; f < amc.frame_count; ++f) {
    const auto r = testing::ModelMatrices(retargeted, f + frame_offset);
    const auto t = testing::ModelMatrices(amc, f);
    for (const std::string& name : rotation_joints) {
      const int j = s.FindJoint(name);
      a.worst_rotation_deg = std::max(a.worst_rotation_deg, testing::RotationAngleDegrees(testing::RotationPart(r[j]), testing::RotationPart(t[j])));
    }
    for (int j = 0; j < s.joint_count(); ++j) {
      const double d = 100.0 * glm::length((glm::dvec3(r[j][3]) - glm::dvec3(r[0][3])) - (glm::dvec3(t[j][3]) - glm::dvec3(t[0][3])));
      sum += d, ++count;
      if (d > a.worst_position_cm) a.worst_position_cm = d, a.worst_at = s.joints[j].name + " frame " + std::to_string(f);
    }
  }
  a.mean_position_cm = sum / static_cast<double>(count);
  return a;
}

TEST(DataRetarget, MotionbuilderBvhOntoAsfGivesTheAmcBack) {
  WAVANIM_REQUIRE_DATA(data);
  const ImportedClip bvh = ImportBvhFile(data + "/cmu/mb2010/02_01.bvh");
  const ImportedClip amc = ImportAmcFile(data + "/cmu-amc/02/02_01.amc", ImportOptions{});
  const RetargetMap map = FindRetargetMap(*bvh.clip.skeleton, *amc.clip.skeleton);
  const Clip out = RetargetClip(bvh.clip, amc.clip.skeleton, map);
  ASSERT_EQ(out.frame_count, amc.clip.frame_count + 1);
  // Every ASF bone with DOFs has its Motionbuilder joint (the fingers by role or name).
  std::vector<std::string> rotated;
  for (int j = 0; j < amc.clip.skeleton->joint_count(); ++j)
    if (amc.clip.skeleton->HasEulerRotation(j)) {
      EXPECT_GE(map.source_of[j], 0) << amc.clip.skeleton->joints[j].name;
      if (map.source_of[j] >= 0) rotated.push_back(amc.clip.skeleton->joints[j].name);
    }
  const Agreement a = Agree(out, amc.clip, 1, rotated);
  std::printf("mb2010 02_01 -> 02.asf: worst rotation %.5f deg, joint positions mean %.4f cm, worst %.4f cm\n", a.worst_rotation_deg,
              a.mean_position_cm, a.worst_position_cm);
  // Both sides have the same world rotations (docs: cmu/mb2010), so the
  // retarget is exact up to float rounding of the channels.
  EXPECT_LT(a.worst_rotation_deg, 0.01);
  EXPECT_LT(a.worst_position_cm, 0.01);
}

// The four subjects whose trials are in both folders. Not exact: cgspeed
// fitted the motion to a figure of other proportions (shorter thighs, longer
// shins, one spine and one neck joint less), so relative to the root the
// knees sit ~5.5 cm and the hands ~11 cm from the AMC's (02_01: 4.4 cm mean
// over all joints when written; 5.9 with the Daz collars followed, 7.2
// without the rest-pose correction; docs/retarget.md#cmu-daz).
TEST(DataRetarget, DazBvhOntoAsfIsCloseToTheAmc) {
  WAVANIM_REQUIRE_DATA(data);
  struct Pair { const char* daz; const char* amc; };
  const Pair pairs[] = {{"02/02_01.bvh", "02/02_01.amc"}, {"03/03_01.bvh", "03/03_01.amc"},
                        {"05/05_01.bvh", "05/md_walk.amc"}, {"07/07_03.bvh", "07/walk_03.amc"}};
  for (const Pair& p : pairs) {
    const ImportedClip bvh = ImportBvhFile(data + "/cmu/daz/" + p.daz);
    ImportOptions amc_options;
    const std::string amc_path = data + "/cmu-amc/" + p.amc;
    const ImportedClip amc = ImportAmcFile(amc_path, amc_options);
    const RetargetMap map = FindRetargetMap(*bvh.clip.skeleton, *amc.clip.skeleton);
    const Clip out = RetargetClip(bvh.clip, amc.clip.skeleton, map, {.reference_frame = 0});  // the T-pose
    ASSERT_EQ(out.frame_count, amc.clip.frame_count + 1) << p.daz;
    // (Rotations are not compared: the two rest poses differ, so do the joints' frames.)
    const Agreement a = Agree(out, amc.clip, 1, {});
    std::printf("daz %s -> %s: joint positions mean %.3f cm, worst %.3f cm (%s)\n", p.daz, p.amc, a.mean_position_cm, a.worst_position_cm,
                a.worst_at.c_str());
    EXPECT_LT(a.mean_position_cm, 6.0) << p.daz;
  }
}

// Every Daz-friendly clip (subject 16's use ASF bone names under a `hip`
// root) plays on an ASF skeleton: a valid clip with finite samples, whose
// root is the source hips' position times one constant (the hip-height
// ratio) at every frame. (Some source clips stand a metre below their floor,
// 07_12 and 09_10: the retarget keeps that, scaled.)
TEST(DataRetarget, EveryDazClipPlaysOnAnAsfSkeleton) {
  WAVANIM_REQUIRE_DATA(data);
  const ImportedClip amc = ImportAmcFile(data + "/cmu-amc/02/02_01.amc", ImportOptions{});
  const std::vector<std::string> files = testing::FilesWithExtension(data + "/cmu/daz", ".bvh");
  ASSERT_GE(files.size(), 50u);
  for (const std::string& file : files) {
    const ImportedClip bvh = ImportBvhFile(file);
    const Clip out = RetargetClip(bvh.clip, amc.clip.skeleton, FindRetargetMap(*bvh.clip.skeleton, *amc.clip.skeleton));
    ASSERT_EQ(out.Validate(), "") << file;
    const int hips = bvh.clip.skeleton->FindJoint("hip");
    double low = 1e9, high = -1e9;
    for (int f = 0; f < out.frame_count; f += 10) {
      const glm::dvec3 src(testing::ModelMatrices(bvh.clip, f)[hips][3]), dst(testing::ModelMatrices(out, f)[0][3]);
      if (glm::length(src) < 0.1) continue;
      const double k = glm::length(dst) / glm::length(src);
      low = std::min(low, k), high = std::max(high, k);
    }
    EXPECT_LT(high - low, 1e-4) << file;
    EXPECT_GT(low, 0.8) << file;  // CMU subjects' hips stand 0.9-1.0 m high, the Daz figure's 0.85 m
    EXPECT_LT(high, 1.3) << file;
  }
}

}  // namespace
}  // namespace wavanim

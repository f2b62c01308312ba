// CMU's own BVH conversions (cmu/mb2010/01_01.bvh, 02_01.bvh) of the AMC clips
// cmu-amc/01/01_01.amc and 02/02_01.amc, with one T-pose frame 0 added: the
// independent check that our ASF/AMC semantics (axis, dof order, units) are
// right. BVH frame k+1 = AMC frame k.
//
// Joint mapping (BVH joint = the ASF bone whose rotation it carries, placed at
// the bone's start). The Motionbuilder-friendly BVH drops the ASF `thorax`
// and `lwrist`/`rwrist` bone vectors (zero OFFSETs on Neck, the shoulders and
// the finger bases), so positions are compared for the hips, legs, feet and
// spine up to Spine1 only; rotations for every mapped joint.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_support.h"
#include "wavanim/bake/import/asf_amc.h"
#include "wavanim/bake/import/bvh.h"

namespace wavanim {
namespace {

struct Mapping {
  const char* bvh;
  const char* asf;
  bool compare_position;
};

const Mapping kMapping[] = {
    {"Hips", "root", true},
    {"LHipJoint", "lhipjoint", true},    {"LeftUpLeg", "lfemur", true},   {"LeftLeg", "ltibia", true},
    {"LeftFoot", "lfoot", true},         {"LeftToeBase", "ltoes", true},
    {"RHipJoint", "rhipjoint", true},    {"RightUpLeg", "rfemur", true},  {"RightLeg", "rtibia", true},
    {"RightFoot", "rfoot", true},        {"RightToeBase", "rtoes", true},
    {"LowerBack", "lowerback", true},    {"Spine", "upperback", true},    {"Spine1", "thorax", true},
    {"Neck", "lowerneck", false},        {"Neck1", "upperneck", false},   {"Head", "head", false},
    {"LeftShoulder", "lclavicle", false}, {"LeftArm", "lhumerus", false}, {"LeftForeArm", "lradius", false},
    {"LeftHand", "lwrist", false},       {"LeftFingerBase", "lhand", false}, {"LeftHandIndex1", "lfingers", false},
    {"LThumb", "lthumb", false},
    {"RightShoulder", "rclavicle", false}, {"RightArm", "rhumerus", false}, {"RightForeArm", "rradius", false},
    {"RightHand", "rwrist", false},      {"RightFingerBase", "rhand", false}, {"RightHandIndex1", "rfingers", false},
    {"RThumb", "rthumb", false},
};

void CompareClip(const std::string& data, const std::string& trial) {
  const std::string subject = trial.substr(0, 2);
  const ImportedClip bvh = ImportBvhFile(data + "/cmu/mb2010/" + trial + ".bvh");
  ImportOptions options;
  const ImportedClip amc = ImportAmcFile(data + "/cmu-amc/" + subject + "/" + trial + ".amc", options);
  ASSERT_EQ(bvh.clip.frame_count, amc.clip.frame_count + 1);
  ASSERT_NEAR(bvh.source.unit_in_metres, amc.source.unit_in_metres, 1e-12) << "BVH unit guess: " << bvh.source.unit_reason;
  const Skeleton& bs = *bvh.clip.skeleton;
  const Skeleton& as = *amc.clip.skeleton;
  double worst_angle = 0, worst_position_cm = 0;
  std::string worst_angle_at, worst_position_at;
  for (int f = 0; f < amc.clip.frame_count; ++f) {
    const auto bm = testing::ModelMatrices(bvh.clip, f + 1);
    const auto am = testing::ModelMatrices(amc.clip, f);
    for (const Mapping& m : kMapping) {
      const int bj = bs.FindJoint(m.bvh), aj = as.FindJoint(m.asf);
      ASSERT_GE(bj, 0) << m.bvh;
      ASSERT_GE(aj, 0) << m.asf;
      const double angle = testing::RotationAngleDegrees(testing::RotationPart(bm[bj]), testing::RotationPart(am[aj]));
      if (angle > worst_angle) worst_angle = angle, worst_angle_at = std::string(m.bvh) + " frame " + std::to_string(f);
      if (m.compare_position) {
        const double d = 100.0 * glm::length(glm::dvec3(bm[bj][3]) - glm::dvec3(am[aj][3]));
        if (d > worst_position_cm) worst_position_cm = d, worst_position_at = std::string(m.bvh) + " frame " + std::to_string(f);
      }
    }
  }
  std::printf("%s: worst rotation difference %.6f deg (%s), worst position difference %.6f cm (%s)\n", trial.c_str(),
              worst_angle, worst_angle_at.c_str(), worst_position_cm, worst_position_at.c_str());
  EXPECT_LT(worst_angle, 0.001) << worst_angle_at;
  EXPECT_LT(worst_position_cm, 0.001) << worst_position_at;
}

TEST(DataAsfAmcVsBvh, Trial01_01) {
  WAVANIM_REQUIRE_DATA(data);
  CompareClip(data, "01_01");
}

TEST(DataAsfAmcVsBvh, Trial02_01) {
  WAVANIM_REQUIRE_DATA(data);
  CompareClip(data, "02_01");
}

}  // namespace
}  // namespace wavanim

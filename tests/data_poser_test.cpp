// The poser on real rigs from ../shared/data (skips without it).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "test_support.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/ik/poser.h"
#include "wavanim/ik/solver_skeleton.h"

namespace wavanim {
namespace {

// CesiumMan (glTF: quaternion joints, every joint's translation and scale animated):
// a top leaf moved 10 cm sideways with the two lowest pinned, through a SolverSkeleton, written back as quaternions.
TEST(DataPoser, PosesAGltfRigWithQuaternionJoints) {
  WAVANIM_REQUIRE_DATA(data);
  const ImportedClip man = ImportClip(data + "/gltf/CesiumMan/CesiumMan.glb");
  const Skeleton& rig = *man.clip.skeleton;
  const std::vector<float> current = man.clip.FrameValues(10);
  const SolverSkeleton solver(rig, current);
  Poser poser(solver.skeleton(), nullptr);
  const auto start = PoseJointPositions(rig, current);
  // The leaves: the lowest two are the feet, the highest the head or a hand.
  std::vector<int> leaves;
  for (int j = 0; j < rig.joint_count(); ++j) {
    bool leaf = true;
    for (int k = 0; k < rig.joint_count(); ++k) leaf = leaf && rig.joints[static_cast<std::size_t>(k)].parent != j;
    if (leaf) leaves.push_back(j);
  }
  ASSERT_GE(leaves.size(), 4u);
  const int up = RestPoseUpAxis(rig);
  std::sort(leaves.begin(), leaves.end(), [&](int a, int b) { return start[a][up] < start[b][up]; });
  const int foot_a = leaves[0], foot_b = leaves[1];
  int hand = leaves.back();
  Constraint reach;
  reach.a.joint = hand;
  glm::dvec3 sideways(0.0);
  sideways[(up + 1) % 3] = 0.1;  // 10 cm across: reachable by bending, with the feet where they are
  reach.target = start[static_cast<std::size_t>(hand)] + sideways;
  std::vector<Constraint> constraints = {reach};
  for (const int foot : {foot_a, foot_b}) {
    Constraint pin;
    pin.type = ConstraintType::kFixed;
    pin.a.joint = foot;
    pin.target = start[static_cast<std::size_t>(foot)];
    constraints.push_back(pin);
  }
  poser.SetConstraints(constraints);
  const PoseSolution solution = poser.Solve(solver.current(), PoserOptions{});
  EXPECT_LT(solution.max_point_residual_mm, 1.0) << LmStatusName(solution.lm.status) << " after " << solution.lm.iterations << " iterations, joint " << rig.joints[hand].name;
  const auto solved = PoseJointPositions(rig, solver.ToRig(solution.values));
  EXPECT_LT(glm::length(solved[static_cast<std::size_t>(hand)] - reach.target), 1e-3);
  EXPECT_LT(glm::length(solved[static_cast<std::size_t>(foot_a)] - start[static_cast<std::size_t>(foot_a)]), 1e-3);
  // Bone lengths are the rig's, below the hips (whose translation the solve moves: the
  // armature nodes above them have no channels).
  std::vector<char> animated(static_cast<std::size_t>(rig.joint_count()), 0);
  for (const Channel& c : rig.channels) animated[static_cast<std::size_t>(c.joint)] = 1;
  int bones = 0;
  for (int j = 1; j < rig.joint_count(); ++j) {
    const int p = rig.joints[static_cast<std::size_t>(j)].parent;
    if (!animated[static_cast<std::size_t>(p)]) continue;
    ++bones;
    EXPECT_NEAR(glm::length(solved[j] - solved[p]), glm::length(start[j] - start[p]), 1e-5) << "bone " << j;
  }
  EXPECT_GT(bones, 15);
}

// The issue's example: a prior trained on CMU subjects posing CesiumMan (a
// glTF rig whose joints are node0 ... node21: paired by --map) through
// `wavanim pose`, its hand moved with its feet pinned.
class DataPoserCli : public testing::ScratchDirTest {};

TEST_F(DataPoserCli, ACmuPriorPosesCesiumMan) {
  WAVANIM_REQUIRE_DATA(data);
  const testing::ToolResult train = testing::RunTool("train-prior " + data + "/cmu-amc/01 -o " + Path("cmu.wprior") +
                                                     " --components 5 --factors 3 --iterations 30 --quiet");
  ASSERT_EQ(train.exit_code, 0) << train.out;
  {
    std::ofstream f(Path("c.json"));
    f << R"({"constraints": [{"type": "point", "joint": "node18", "target": [0.35, 1.0, -0.25]},
                             {"type": "fixed", "joint": "node9"}, {"type": "fixed", "joint": "node5"}]})";
  }
  const std::string map = "node2=root,node11=lowerback,node12=thorax,node19=lowerneck,node20=head,node16=lhumerus,node17=lradius,"
                          "node18=lwrist,node13=rhumerus,node14=rradius,node15=rwrist,node7=lfemur,node8=ltibia,node9=lfoot,"
                          "node10=ltoes,node3=rfemur,node4=rtibia,node5=rfoot,node6=rtoes";
  const testing::ToolResult r = testing::RunTool("pose --skeleton " + data + "/gltf/CesiumMan/CesiumMan.glb --prior " + Path("cmu.wprior") +
                                                 " --constraints " + Path("c.json") + " --map " + map + " -o " + Path("pose.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("solved on the prior's skeleton (19 joints paired"), std::string::npos) << r.out;
  std::ifstream in(Path("pose.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_LT(j["max_point_residual_mm"].get<double>(), 1.0);
  EXPECT_TRUE(std::isfinite(j["prior_energy"].get<double>()));
}

// train-prior with its defaults on four CMU AMC subjects and a BVH subject of
// another lab (ACCAD, retargeted from a frame of its motion), the fifth CMU
// subject (35) held out: the prior must score above the single Gaussian on
// the person it never saw (65.5 against 36.9 per pose; the paper's K = 70,
// q = 5 without a background scored 35.1).
TEST_F(DataPoserCli, DefaultPriorBeatsTheGaussianOnAHeldOutSubject) {
  WAVANIM_REQUIRE_DATA(data);
  const std::string a = data + "/cmu-amc/";
  const testing::ToolResult train = testing::RunTool("train-prior " + a + "01 " + a + "02 " + a + "05 " + a + "07 " + a + "35 " + data +
                                                     "/accad/Male2 -o " + Path("p.wprior") + " --report " + Path("p.json") + " --quiet");
  ASSERT_EQ(train.exit_code, 0) << train.out;
  std::ifstream in(Path("p.json"));
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["held_out_subjects"].size(), 1u) << j.dump();
  EXPECT_GT(j["held_out_log_likelihood"].get<double>(), j["held_out_log_likelihood_gaussian"].get<double>()) << j.dump();
}

}  // namespace
}  // namespace wavanim

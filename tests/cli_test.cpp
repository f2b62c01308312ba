// The `wavanim` tool end to end: exit codes, messages, and atomic outputs.
#include <gtest/gtest.h>

#include <cstdlib>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "test_support.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"

namespace wavanim {
namespace {

namespace fs = std::filesystem;

using Result = testing::ToolResult;
using testing::RunTool;

class Cli : public testing::ScratchDirTest {};

TEST_F(Cli, HelpAndUsageExitCodes) {
  EXPECT_EQ(RunTool("--help").exit_code, 0);
  EXPECT_EQ(RunTool("inspect --help").exit_code, 0);
  EXPECT_EQ(RunTool("convert --help").exit_code, 0);
  EXPECT_EQ(RunTool("").exit_code, 2);
  EXPECT_EQ(RunTool("frobnicate").exit_code, 2);
  EXPECT_EQ(RunTool("inspect").exit_code, 2);
  EXPECT_EQ(RunTool("convert a.bvh").exit_code, 2);
  EXPECT_EQ(RunTool("inspect x.bvh --bogus").exit_code, 2);
}

TEST_F(Cli, DemoWritesBothFormatsThatInspectReads) {
  const Result demo = RunTool("demo --frames 240 --characters 4 --output-dir " + Path("demo"));
  ASSERT_EQ(demo.exit_code, 0) << demo.out;
  EXPECT_NE(demo.out.find("walk.glb"), std::string::npos);
  EXPECT_NE(demo.out.find("walk-ep05.wclip"), std::string::npos) << demo.out;
  EXPECT_NE(demo.out.find("played walk.wclip on 4 characters"), std::string::npos) << demo.out;
  EXPECT_TRUE(std::filesystem::exists(Path("demo/walk.wclip")));
  const Result inspect = RunTool("inspect " + Path("demo/walk.bvh"));
  ASSERT_EQ(inspect.exit_code, 0) << inspect.out;
  const auto j = nlohmann::json::parse(inspect.out);
  EXPECT_EQ(j["format"], "bvh");
  EXPECT_EQ(j["joints"], 31);
  EXPECT_EQ(j["frames"], 240);
  EXPECT_EQ(j["unit"]["name"], "cm");
  EXPECT_GT(j["animated_channels"].get<int>(), 25);
  const Result glb = RunTool("inspect " + Path("demo/walk.glb"));
  ASSERT_EQ(glb.exit_code, 0) << glb.out;
  EXPECT_EQ(nlohmann::json::parse(glb.out)["frames"], 240);
}

TEST_F(Cli, ConvertAndCompare) {
  ASSERT_EQ(RunTool("demo --export-only --frames 60 --output-dir " + Path("d")).exit_code, 0);
  ASSERT_EQ(RunTool("convert " + Path("d/walk.bvh") + " -o " + Path("w.glb")).exit_code, 0);
  ASSERT_EQ(RunTool("convert " + Path("w.glb") + " -o " + Path("back.bvh")).exit_code, 0);
  const Result compare = RunTool("compare " + Path("d/walk.bvh") + " " + Path("back.bvh"));
  ASSERT_EQ(compare.exit_code, 0) << compare.out;
  const auto j = nlohmann::json::parse(compare.out);
  EXPECT_LT(j["max_joint_error_cm"].get<double>(), 1e-3);
  EXPECT_LT(j["max_virtual_vertex_error_cm"].get<double>(), 1e-3);
}

// retarget: the walk played on its own skeleton read from glTF comes back;
// usage errors exit 2, a skeleton without a body exits 1 and writes nothing.
TEST_F(Cli, RetargetOntoAnotherFileOfTheSameBody) {
  ASSERT_EQ(RunTool("demo --export-only --frames 120 --output-dir " + Path("d")).exit_code, 0);
  const Result r = RunTool("retarget " + Path("d/walk.bvh") + " --onto " + Path("d/walk.glb") + " -o " + Path("r.bvh"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("LeftUpLeg"), std::string::npos) << r.out;  // the joint list
  const Result compare = RunTool("compare " + Path("d/walk.bvh") + " " + Path("r.bvh"));
  ASSERT_EQ(compare.exit_code, 0) << compare.out;
  EXPECT_LT(nlohmann::json::parse(compare.out)["max_joint_error_cm"].get<double>(), 0.01);
  EXPECT_EQ(RunTool("retarget " + Path("d/walk.bvh") + " -o " + Path("r2.bvh")).exit_code, 2);
  EXPECT_EQ(RunTool("retarget " + Path("d/walk.bvh") + " --onto " + Path("d/walk.glb")).exit_code, 2);
  EXPECT_EQ(RunTool("retarget " + Path("d/walk.bvh") + " --onto " + Path("d/walk.glb") + " -o " + Path("r3.bvh") + " --reference-frame 500").exit_code, 1);
  EXPECT_FALSE(fs::exists(Path("r3.bvh")));
  // --map: pairs over the automatic ones; a malformed pair is a usage error, an unknown joint bad input.
  EXPECT_EQ(RunTool("retarget " + Path("d/walk.bvh") + " --onto " + Path("d/walk.glb") + " -o " + Path("r4.bvh") + " --map Head=,Neck1=Neck1 --quiet").exit_code, 0);
  EXPECT_EQ(RunTool("retarget " + Path("d/walk.bvh") + " --onto " + Path("d/walk.glb") + " -o " + Path("r5.bvh") + " --map Head").exit_code, 2);
  const Result unknown = RunTool("retarget " + Path("d/walk.bvh") + " --onto " + Path("d/walk.glb") + " -o " + Path("r5.bvh") + " --map Head=Nope");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.out.find("Nope"), std::string::npos) << unknown.out;
  EXPECT_FALSE(fs::exists(Path("r5.bvh")));
}

TEST_F(Cli, TrainAndEvaluateAPosePrior) {
  ASSERT_EQ(RunTool("demo --export-only --frames 1200 --output-dir " + Path("d")).exit_code, 0);
  const Result train = RunTool("train-prior " + Path("d/walk.bvh") + " -o " + Path("walk.wprior") +
                               " --components 3 --factors 2 --iterations 20 --report " + Path("report.json"));
  ASSERT_EQ(train.exit_code, 0) << train.out;
  EXPECT_NE(train.out.find("iteration"), std::string::npos);
  std::ifstream report_file(Path("report.json"));
  const auto report = nlohmann::json::parse(report_file);
  EXPECT_EQ(report["dimension"], 90);
  EXPECT_EQ(report["training_poses"], 300);
  EXPECT_GT(report["train_log_likelihood"].get<double>(), report["train_log_likelihood_gaussian"].get<double>());
  const Result eval = RunTool("eval-prior " + Path("walk.wprior") + " " + Path("d/walk.bvh") + " --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.out;
  const auto j = nlohmann::json::parse(eval.out);
  EXPECT_EQ(j["poses"], 300);
  EXPECT_NEAR(j["mfa_log_likelihood"].get<double>(), report["train_log_likelihood"].get<double>(), 1e-6);
  // Same inputs and seed: the same bytes.
  ASSERT_EQ(RunTool("train-prior " + Path("d/walk.bvh") + " -o " + Path("again.wprior") +
                    " --components 3 --factors 2 --iterations 20 --quiet").exit_code, 0);
  std::ifstream a(Path("walk.wprior"), std::ios::binary), b(Path("again.wprior"), std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
  // --mirror trains on each clip and its mirror image: twice the poses.
  ASSERT_EQ(RunTool("train-prior " + Path("d/walk.bvh") + " -o " + Path("mirrored.wprior") +
                    " --components 3 --factors 2 --iterations 5 --mirror --quiet --report " + Path("mirrored.json")).exit_code, 0);
  std::ifstream mirrored_report(Path("mirrored.json"));
  EXPECT_EQ(nlohmann::json::parse(mirrored_report)["training_poses"], 600);
  // --retarget adds clips of another skeleton (here the walk itself, from glTF): 300 more poses.
  ASSERT_EQ(RunTool("convert " + Path("d/walk.bvh") + " -o " + Path("walk.glb")).exit_code, 0);
  ASSERT_EQ(RunTool("train-prior " + Path("d/walk.bvh") + " -o " + Path("retargeted.wprior") + " --retarget " + Path("walk.glb") +
                    " --components 3 --factors 2 --iterations 5 --quiet --report " + Path("retargeted.json")).exit_code, 0);
  std::ifstream retargeted_report(Path("retargeted.json"));
  EXPECT_EQ(nlohmann::json::parse(retargeted_report)["training_poses"], 600);
  // Mixed sources: a clip of another skeleton among the inputs (the walk as
  // glTF, quaternion joints, in its own folder: another subject) is
  // retargeted onto the layout of the most seconds; --subject-cap thins each subject.
  fs::create_directories(Path("other"));
  fs::copy_file(Path("walk.glb"), Path("other/walk.glb"));
  const Result mixed = RunTool("train-prior " + Path("d/walk.bvh") + " " + Path("other/walk.glb") + " -o " + Path("mixed.wprior") +
                               " --components 3 --factors 2 --iterations 5 --quiet --subject-cap 200 --report " + Path("mixed.json"));
  ASSERT_EQ(mixed.exit_code, 0) << mixed.out;
  EXPECT_NE(mixed.out.find("1 retargeted"), std::string::npos) << mixed.out;
  std::ifstream mixed_report(Path("mixed.json"));
  EXPECT_EQ(nlohmann::json::parse(mixed_report)["training_poses"], 400);  // 2 subjects x 200
  // Errors: a corrupt prior, too many components.
  {
    std::ofstream bad(Path("bad.wprior"));
    bad << "WAVPRIOR but not really";
  }
  EXPECT_EQ(RunTool("eval-prior " + Path("bad.wprior") + " " + Path("d/walk.bvh")).exit_code, 1);
  EXPECT_EQ(RunTool("train-prior " + Path("d/walk.bvh") + " -o " + Path("x.wprior") + " --components 500").exit_code, 1);
  EXPECT_FALSE(fs::exists(Path("x.wprior")));
  EXPECT_EQ(RunTool("train-prior " + Path("d/walk.bvh")).exit_code, 2);
}

TEST_F(Cli, EvalPoserReportsEveryMethod) {
  ASSERT_EQ(RunTool("demo --export-only --frames 1200 --output-dir " + Path("train")).exit_code, 0);
  ASSERT_EQ(RunTool("demo --export-only --frames 300 --output-dir " + Path("test")).exit_code, 0);
  const Result r = RunTool("eval-poser --train " + Path("train/walk.bvh") + " --test " + Path("test/walk.bvh") +
                           " --max-poses 4 --components 2 --factors 2 --json --prior-weight 1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["poses"], 4);
  for (const char* method : {"ik", "pca", "ppca", "lpca", "mfa"}) {
    ASSERT_TRUE(j["methods"].contains(method)) << method;
    EXPECT_EQ(j["methods"][method]["limit_violations"], 0) << method;
    EXPECT_GE(j["methods"][method]["mean_cm"].get<double>(), 0.0);
  }
  // Plain IK from a good start reaches exact six-point constraints.
  EXPECT_LT(j["methods"]["ik"]["residual_mm"].get<double>(), 1.0);
  // The six points as pixels: with the depth free, plain IK reaches them on screen.
  const std::string screen_args = "eval-poser --train " + Path("train/walk.bvh") + " --test " + Path("test/walk.bvh") +
                                  " --max-poses 4 --components 2 --factors 2 --json --prior-weight 1 --constraints six2d";
  const Result screen = RunTool(screen_args + " --free-depth");
  ASSERT_EQ(screen.exit_code, 0) << screen.out;
  const auto s = nlohmann::json::parse(screen.out.substr(screen.out.find('{')));
  EXPECT_EQ(s["constraints"], "six2d");
  for (const char* method : {"ik", "mfa"}) EXPECT_EQ(s["methods"][method]["limit_violations"], 0) << method;
  EXPECT_LT(s["methods"]["ik"]["residual_px"].get<double>(), 0.5);
  // By default the root keeps the start's (the true) depth: the solutions
  // come closer to the truth, the prior's still on its pixels.
  const Result held = RunTool(screen_args);
  ASSERT_EQ(held.exit_code, 0) << held.out;
  const auto h = nlohmann::json::parse(held.out.substr(held.out.find('{')));
  for (const char* method : {"ik", "mfa"})
    EXPECT_LT(h["methods"][method]["mean_cm"].get<double>(), s["methods"][method]["mean_cm"].get<double>()) << method;
  EXPECT_LT(h["methods"]["mfa"]["residual_px"].get<double>(), 0.5);
  EXPECT_EQ(RunTool("eval-poser --train " + Path("train/walk.bvh") + " --test " + Path("test/walk.bvh") + " --constraints four").exit_code, 2);
  EXPECT_EQ(RunTool("eval-poser --train " + Path("train")).exit_code, 2);
  // Leave one folder out: each folder is tested once; the table pools both folds.
  const Result folds = RunTool("eval-poser --folds " + Path("train") + "," + Path("test") + " --max-poses 3 --components 2 --factors 2 --json");
  ASSERT_EQ(folds.exit_code, 0) << folds.out;
  // Each folder holds the walk as .bvh and as .glb: one clip, read once.
  EXPECT_NE(folds.out.find("skipped " + Path("train/walk.glb")), std::string::npos) << folds.out;
  const auto f = nlohmann::json::parse(folds.out.substr(folds.out.find('{')));
  ASSERT_EQ(f["folds"].size(), 2u);
  EXPECT_EQ(f["folds"][0]["test"], Path("train"));
  EXPECT_EQ(f["folds"][0]["poses"].get<int>() + f["folds"][1]["poses"].get<int>(), f["poses"].get<int>());
  EXPECT_EQ(f["poses"], 6);
  for (const char* method : {"ik", "mfa"}) EXPECT_TRUE(f["folds"][1]["mean_cm"].contains(method)) << method;
  // --seeds 2: the evaluation twice, EM seeds 1 and 2 (with --ensemble 2: 1 and 3); the table pools both runs.
  const Result seeded = RunTool("eval-poser --folds " + Path("train") + "," + Path("test") +
                                " --max-poses 3 --components 2 --factors 2 --seeds 2 --ensemble 2 --json");
  ASSERT_EQ(seeded.exit_code, 0) << seeded.out;
  const auto sj = nlohmann::json::parse(seeded.out.substr(seeded.out.find('{')));
  ASSERT_EQ(sj["seeds"].size(), 2u);
  EXPECT_EQ(sj["seeds"][0]["seed"], 1);
  EXPECT_EQ(sj["seeds"][1]["seed"], 3);
  EXPECT_EQ(sj["folds"].size(), 4u);
  EXPECT_EQ(sj["poses"], 6);  // per run
  for (const char* method : {"ik", "mfa"})
    EXPECT_NEAR(sj["methods"][method]["mean_cm"].get<double>(),
                0.5 * (sj["seeds"][0]["mean_cm"][method].get<double>() + sj["seeds"][1]["mean_cm"][method].get<double>()), 1e-9)
        << method;
  EXPECT_EQ(RunTool("eval-poser --folds " + Path("train") + "," + Path("test") + " --seeds 0").exit_code, 2);
  EXPECT_EQ(RunTool("eval-poser --folds " + Path("train") + "," + Path("test") + " --ensemble 0").exit_code, 2);
  EXPECT_EQ(RunTool("eval-poser --folds " + Path("train") + "," + Path("test") + " --train " + Path("train")).exit_code, 2);
  EXPECT_EQ(RunTool("eval-poser --folds " + Path("train")).exit_code, 2);
  EXPECT_EQ(RunTool("eval-poser --train " + Path("train/walk.bvh") + " --test " + Path("test/walk.bvh") + " --background 1").exit_code, 2);
  EXPECT_EQ(RunTool("eval-poser --train " + Path("train/walk.bvh") + " --test " + Path("test/walk.bvh") + " --starts 0").exit_code, 2);
  EXPECT_EQ(RunTool("eval-poser --train " + Path("train/walk.bvh") + " --test " + Path("test/walk.bvh") + " --start-iterations -1").exit_code, 2);
}

TEST_F(Cli, PoseSolvesAConstraintFile) {
  ASSERT_EQ(RunTool("demo --export-only --frames 600 --output-dir " + Path("d")).exit_code, 0);
  ASSERT_EQ(RunTool("train-prior " + Path("d/walk.bvh") + " -o " + Path("p.wprior") + " --components 2 --factors 2 --quiet").exit_code, 0);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream f(Path(name));
    f << text;
  };
  write("c.json", R"({"weights": {"prior": 0},
    "constraints": [{"type": "point", "joint": "LeftHand", "target": [0.4, 1.0, 0.3]},
                    {"type": "fixed", "joint": "RightFoot"},
                    {"type": "distance", "joint": "LeftFoot", "joint_b": "RightFoot", "distance": 0.3}]})");
  const Result r = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("c.json") + " --prior " + Path("p.wprior") +
                           " -o " + Path("pose.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream f(Path("pose.json"));
  const auto j = nlohmann::json::parse(f);
  EXPECT_LT(j["max_point_residual_mm"].get<double>(), 1.0);  // lambda = 0: plain IK reaches it
  EXPECT_EQ(j["channels"].size(), 96u);
  ASSERT_EQ(RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("c.json") + " -o " + Path("pose.bvh")).exit_code, 0);
  // Without --prior, the default prior ($WAVANIM_PRIOR here) gives the same
  // solve as naming it; --prior none is plain IK; a default that is not a file is an error.
  ::setenv("WAVANIM_PRIOR", Path("p.wprior").c_str(), 1);
  const Result by_default = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("c.json") + " -o " + Path("default.json"));
  const Result without = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("c.json") + " --prior none -o " + Path("none.json"));
  ::setenv("WAVANIM_PRIOR", Path("missing.wprior").c_str(), 1);
  const Result missing = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("c.json") + " -o " + Path("missing.json"));
  ::unsetenv("WAVANIM_PRIOR");
  ASSERT_EQ(by_default.exit_code, 0) << by_default.out;
  EXPECT_NE(by_default.out.find("(the default prior)"), std::string::npos) << by_default.out;
  std::ifstream named_file(Path("pose.json")), default_file(Path("default.json"));
  EXPECT_EQ(nlohmann::json::parse(named_file)["channels"], nlohmann::json::parse(default_file)["channels"]);
  ASSERT_EQ(without.exit_code, 0) << without.out;
  EXPECT_NE(without.out.find("no prior"), std::string::npos) << without.out;
  EXPECT_EQ(missing.exit_code, 1) << missing.out;
  EXPECT_NE(missing.out.find("WAVANIM_PRIOR"), std::string::npos) << missing.out;
  EXPECT_FALSE(fs::exists(Path("missing.json")));
  const Result inspect = RunTool("inspect " + Path("pose.bvh"));
  EXPECT_EQ(nlohmann::json::parse(inspect.out)["frames"], 1);
  // Bad constraint files name the file and the JSON path.
  write("bad.json", R"({"constraints": [{"type": "point", "joint": "LeftHnd", "target": [0, 0, 0]}]})");
  Result bad = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("bad.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("bad.json:constraints[0].joint: unknown joint 'LeftHnd'"), std::string::npos) << bad.out;
  // Screen constraints with a camera; a depth constraint holds the root
  // where it is (no "depth" given), needs the camera and is screen-only.
  const glm::dmat4 vp = glm::perspective(glm::radians(40.0), 16.0 / 9.0, 0.1, 100.0) *
                        glm::lookAt(glm::dvec3(0.0, 1.0, 4.0), glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(0, 1, 0));
  nlohmann::json camera = {{"viewport", {0, 0, 1920, 1080}}};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) camera["view_projection"].push_back(vp[col][row]);
  nlohmann::json screen = {{"camera", camera},
                           {"constraints", {{{"type", "point"}, {"space", "screen"}, {"joint", "LeftHand"}, {"target", {900, 400}}},
                                            {{"type", "depth"}, {"joint", "Hips"}}}}};
  write("screen.json", screen.dump());
  const Result on_screen = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("screen.json") + " -o " + Path("screen_pose.json"));
  EXPECT_EQ(on_screen.exit_code, 0) << on_screen.out;
  screen["constraints"][1]["space"] = "world";
  write("depth_world.json", screen.dump());
  bad = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("depth_world.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("depth_world.json:constraints[1]: a depth constraint is through the camera"), std::string::npos) << bad.out;
  screen.erase("camera");
  screen["constraints"][1].erase("space");
  write("depth_no_camera.json", screen.dump());
  bad = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("depth_no_camera.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("needs the camera"), std::string::npos) << bad.out;
  write("empty.json", R"({"constraints": []})");
  bad = RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("empty.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("empty"), std::string::npos) << bad.out;
  write("nan.json", R"({"constraints": [{"type": "point", "joint": "LeftHand", "target": [0, "x", 0]}]})");
  EXPECT_EQ(RunTool("pose --skeleton " + Path("d/walk.bvh") + " --constraints " + Path("nan.json")).exit_code, 1);
  EXPECT_EQ(RunTool("pose --skeleton " + Path("d/walk.bvh")).exit_code, 2);
}

// A prior trained on the Euler walk posing the same walk converted to a glTF
// rig (quaternion joints): solved on the prior's skeleton, finished on the rig.
TEST_F(Cli, PoseServesAQuaternionRigWithAPriorOfAnotherSkeleton) {
  ASSERT_EQ(RunTool("demo --export-only --frames 600 --output-dir " + Path("d")).exit_code, 0);
  ASSERT_EQ(RunTool("train-prior " + Path("d/walk.bvh") + " -o " + Path("p.wprior") + " --components 3 --factors 2 --quiet").exit_code, 0);
  ASSERT_EQ(RunTool("convert " + Path("d/walk.bvh") + " -o " + Path("rig.glb")).exit_code, 0);
  const ImportedClip rig = ImportClip(Path("rig.glb"));
  const Skeleton& s = *rig.clip.skeleton;
  const auto start = PoseJointPositions(s, rig.clip.FrameValues(0));
  const int hand = s.FindJoint("LeftHand"), foot = s.FindJoint("RightFoot");
  const glm::dvec3 target = start[static_cast<std::size_t>(hand)] + glm::dvec3(0.1, 0.15, 0.05);
  {
    std::ofstream f(Path("c.json"));
    f << R"({"constraints": [{"type": "point", "joint": "LeftHand", "target": [)" << target.x << ", " << target.y << ", " << target.z
      << R"(]}, {"type": "fixed", "joint": "RightFoot"}, {"type": "fixed", "joint": "LeftFoot"}]})";
  }
  const Result r = RunTool("pose --skeleton " + Path("rig.glb") + " --prior " + Path("p.wprior") + " --constraints " + Path("c.json") +
                           " -o " + Path("pose.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("solved on the prior's skeleton"), std::string::npos) << r.out;
  std::ifstream f(Path("pose.json"));
  const auto j = nlohmann::json::parse(f);
  EXPECT_LT(j["max_point_residual_mm"].get<double>(), 1.0);
  ASSERT_EQ(j["channels"].size(), static_cast<std::size_t>(s.channel_count()));
  std::vector<float> solved;
  for (const auto& c : j["channels"]) solved.push_back(c["value"].get<float>());
  const auto end = PoseJointPositions(s, solved);
  EXPECT_LT(glm::length(end[static_cast<std::size_t>(hand)] - target), 1e-3);
  EXPECT_LT(glm::length(end[static_cast<std::size_t>(foot)] - start[static_cast<std::size_t>(foot)]), 1e-3);
  // The prior shaped the pose: -ln p of the solution on the prior's skeleton is reported.
  EXPECT_TRUE(j.contains("prior_energy"));
  EXPECT_NE(j["prior_energy"].get<double>(), 0.0);
}

TEST_F(Cli, BadInputFailsWithOneLineAndLeavesNothingBehind) {
  {
    std::ofstream bad(Path("bad.bvh"));
    bad << "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1\nnan\n";
  }
  const Result r = RunTool("convert " + Path("bad.bvh") + " -o " + Path("out.glb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("bad.bvh:11:"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  // Nothing written: no output, no temporary file.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  const Result missing = RunTool("inspect " + Path("missing.bvh"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.out.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace wavanim

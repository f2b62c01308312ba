// `wavanim bake / export / eval` end to end on generated clips.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "test_support.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"

namespace wavanim {
namespace {

namespace fs = std::filesystem;

using Result = testing::ToolResult;
using testing::RunTool;
using testing::Slurp;

class CodecCli : public testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    fs::create_directories(dir_ / "in" / "sub");
    for (int i = 0; i < 3; ++i) {
      SyntheticWalkOptions o;
      o.frames = 150 + 40 * i;
      o.speed = 0.5 * i;  // walk1: 0.5 m/s;
      o.turn_degrees_per_second = 0;
      ExportBvhFile(MakeSyntheticWalk(o), (dir_ / "in" / (i == 2 ? "sub" : "") / ("walk" + std::to_string(i) + ".bvh")).string(), {}, nullptr);
    }
  }
  std::string P(const std::string& name) const { return Path(name); }
};

TEST_F(CodecCli, BakeExportEvalRoundTrip) {
  const Result bake = RunTool("bake " + P("in/walk0.bvh") + " -o " + P("walk.wclip") + " --max-error 0.05 --selection standard --report " + P("r.json") + " --quiet");
  ASSERT_EQ(bake.exit_code, 0) << bake.out;
  const auto report = nlohmann::json::parse(Slurp(P("r.json")));
  EXPECT_TRUE(report["target_met"].get<bool>());
  EXPECT_LE(report["max_vv_error_cm"].get<double>(), 0.05);
  EXPECT_EQ(report["compressed_bytes"].get<std::size_t>(), fs::file_size(P("walk.wclip")));
  const Result eval = RunTool("eval " + P("in/walk0.bvh") + " " + P("walk.wclip"));
  ASSERT_EQ(eval.exit_code, 0) << eval.out;
  const auto metrics = nlohmann::json::parse(eval.out);
  EXPECT_NEAR(metrics["max_vv_error_cm"].get<double>(), report["max_vv_error_cm"].get<double>(), 1e-3);
  // Export writes the source's hierarchy: the header lines match the original's.
  ASSERT_EQ(RunTool("export " + P("walk.wclip") + " -o " + P("back.bvh")).exit_code, 0);
  const std::string a = Slurp(P("in/walk0.bvh")), b = Slurp(P("back.bvh"));
  EXPECT_EQ(a.substr(0, a.find("MOTION")), b.substr(0, b.find("MOTION")));
  const Result compare = RunTool("compare " + P("in/walk0.bvh") + " " + P("back.bvh"));
  ASSERT_EQ(compare.exit_code, 0) << compare.out;
  EXPECT_LE(nlohmann::json::parse(compare.out)["max_virtual_vertex_error_cm"].get<double>(), 0.051);
}

// inspect tells how a .wclip is stored and what the runtime holds once it is loaded.
TEST_F(CodecCli, InspectReportsTheAssetsFormAndBytesInMemory) {
  ASSERT_EQ(RunTool("bake " + P("in/walk0.bvh") + " -o " + P("r.wclip") + " --selection standard --quiet").exit_code, 0);
  ASSERT_EQ(RunTool("bake " + P("in/walk0.bvh") + " -o " + P("c.wclip") + " --selection standard --coding range --levels 2 --quiet").exit_code, 0);
  const auto resident = nlohmann::json::parse(RunTool("inspect " + P("r.wclip")).out)["asset"];
  EXPECT_EQ(resident["file_coding"], "resident");
  EXPECT_EQ(resident["loaded_form"], "resident");
  EXPECT_EQ(resident["bytes_in_memory"], resident["file_bytes"]);
  EXPECT_EQ(resident["file_bytes"].get<std::size_t>(), fs::file_size(P("r.wclip")));
  EXPECT_EQ(resident["levels_of_detail"], 2);
  const auto compact = nlohmann::json::parse(RunTool("inspect " + P("c.wclip")).out)["asset"];
  EXPECT_EQ(compact["file_coding"], "range");
  EXPECT_EQ(compact["loaded_form"], "packed");  // 2 levels: coefficient planes
  EXPECT_EQ(compact["wavelet_levels"], 2);
  EXPECT_EQ(compact["levels_of_detail"], 3);
  EXPECT_GT(compact["bytes_in_memory"].get<std::size_t>(), compact["file_bytes"].get<std::size_t>());
}

TEST_F(CodecCli, StrippedSkeletonNeedsSkeletonFrom) {
  ASSERT_EQ(RunTool("bake " + P("in/walk0.bvh") + " -o " + P("s.wclip") + " --strip-skeleton --selection standard --quiet").exit_code, 0);
  const Result fail = RunTool("export " + P("s.wclip") + " -o " + P("x.bvh"));
  EXPECT_EQ(fail.exit_code, 1);
  EXPECT_NE(fail.out.find("--skeleton"), std::string::npos) << fail.out;
  EXPECT_FALSE(fs::exists(P("x.bvh")));
  EXPECT_EQ(RunTool("export " + P("s.wclip") + " -o " + P("x.bvh") + " --skeleton-from " + P("in/walk0.bvh")).exit_code, 0);
  // The wrong skeleton is refused.
  const Result wrong = RunTool("eval " + P("in/walk1.bvh") + " " + P("s.wclip") + " --skeleton-from " + P("in/walk1.bvh"));
  EXPECT_NE(wrong.exit_code, 0);
}

TEST_F(CodecCli, FolderBakeIsDeterministicWhateverTheThreadCount) {
  const Result one = RunTool("bake " + P("in") + " -o " + P("out1") + " --max-error 0.1 --selection standard --threads 1 --quiet");
  ASSERT_EQ(one.exit_code, 0) << one.out;
  const Result two = RunTool("bake " + P("in") + " -o " + P("out2") + " --max-error 0.1 --selection standard --threads 2");
  ASSERT_EQ(two.exit_code, 0) << two.out;
  EXPECT_NE(two.out.find("3 clips, 0 failed"), std::string::npos) << two.out;
  for (const char* name : {"walk0.wclip", "walk1.wclip", "sub/walk2.wclip"}) {
    ASSERT_TRUE(fs::exists(dir_ / "out1" / name)) << name;
    EXPECT_EQ(Slurp(dir_ / "out1" / name), Slurp(dir_ / "out2" / name)) << name;
  }
  const auto report = nlohmann::json::parse(Slurp(dir_ / "out2" / "bake_report.json"));
  ASSERT_EQ(report.size(), 3u);
  for (const char* key : {"input", "frames", "channels", "animated_channels", "sample_rate", "raw_bytes", "compressed_bytes", "ratio", "ep_cm",
                          "max_joint_error_cm", "max_vv_error_cm", "foot_contact_error_cm", "bake_ms"})
    EXPECT_TRUE(report[0].contains(key)) << key;
  const std::string csv = Slurp(dir_ / "out2" / "bake_report.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST_F(CodecCli, BadInputsGiveClearErrorsAndNoOutput) {
  std::ofstream(P("bad.wclip")) << "WCLP this is not a clip";
  const Result r = RunTool("export " + P("bad.wclip") + " -o " + P("o.bvh"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("bad.wclip"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(P("o.bvh")));
  EXPECT_EQ(RunTool("bake " + P("in/walk0.bvh") + " -o " + P("o.wclip") + " --max-error 0.1 --ep 0.1").exit_code, 2);
  EXPECT_EQ(RunTool("bake " + P("in/walk0.bvh") + " -o " + P("o.wclip") + " --foot NoSuchJoint").exit_code, 2);
  EXPECT_EQ(RunTool("bake " + P("in/walk0.bvh") + " -o " + P("o.wclip") + " --coding zip").exit_code, 2);
  EXPECT_FALSE(fs::exists(P("o.wclip")));
}

TEST_F(CodecCli, FootIkBakesAndReportsFootskate) {
  ASSERT_EQ(RunTool("bake " + P("in/walk1.bvh") + " -o " + P("b.wclip") + " --ep 0.5 --foot-ik --selection standard --quiet --report " + P("b.json")).exit_code, 0);
  const auto b = nlohmann::json::parse(Slurp(P("b.json")));
  EXPECT_TRUE(b["foot_ik"].get<bool>());
  EXPECT_LE(b["ep_cm"].get<double>(), 0.5);
  EXPECT_TRUE(b.contains("foot_contact_error_cm"));
}

TEST_F(CodecCli, RateDistortionSweepWritesCsvAndPlots) {
  const Result r = RunTool("rd " + P("in/walk0.bvh") + " -o " + P("rd") + " --targets 0.5,2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string csv = Slurp(dir_ / "rd" / "rd.csv");
  // Header + 2 targets x (pca, paper, standard, optimized, optimized+foot-ik).
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 5) << csv;
  for (const char* method : {",pca,", ",paper,", ",standard,", ",optimized,", ",optimized+foot-ik,"}) EXPECT_NE(csv.find(method), std::string::npos) << method;
  EXPECT_EQ(csv.find(",0\n"), std::string::npos) << "every target met:\n" << csv;
  EXPECT_NE(Slurp(dir_ / "rd" / "rd_ratio.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(RunTool("rd " + P("in/walk0.bvh") + " -o " + P("rd2") + " --metric bogus").exit_code, 2);
  // A reference codec's total: one more legend entry and point, its ratio
  // against the inputs' raw bytes printed.
  const Result with = RunTool("rd " + P("in/walk0.bvh") + " -o " + P("rd3") + " --targets 2 --reference \"Other codec=1000@0.5\"");
  ASSERT_EQ(with.exit_code, 0) << with.out;
  EXPECT_NE(with.out.find("Other codec"), std::string::npos) << with.out;
  EXPECT_NE(Slurp(dir_ / "rd3" / "rd_ratio.svg").find("Other codec"), std::string::npos);
  const Result bad = RunTool("rd " + P("in/walk0.bvh") + " -o " + P("rd4") + " --reference 1000@0.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("NAME=BYTES@CM"), std::string::npos) << bad.out;
}

// `wavanim sample`: the runtime's joint positions, which the viewer's WebAssembly
// build is tested against; they agree with the source within the bake's error.
TEST_F(CodecCli, SamplePrintsTheRuntimesJointPositions) {
  ASSERT_EQ(RunTool("bake " + P("in/walk1.bvh") + " -o " + P("w.wclip") + " --max-error 0.05 --quiet").exit_code, 0);
  const Result sample = RunTool("sample " + P("w.wclip") + " --times 0,0.5");
  ASSERT_EQ(sample.exit_code, 0) << sample.out;
  const auto j = nlohmann::json::parse(sample.out);
  const ImportedClip source = ImportClip(P("in/walk1.bvh"));
  const int joints = source.clip.skeleton->joint_count();
  ASSERT_EQ(j["joints"].size(), static_cast<std::size_t>(joints));
  ASSERT_EQ(j["positions"].size(), 2u);
  const std::vector<glm::dvec3> truth = ComputeClipJointPositions(source.clip);
  const int frame = static_cast<int>(std::lround(0.5 * source.clip.sample_rate));
  double worst = 0.0;
  for (int k = 0; k < joints; ++k)
    for (int a = 0; a < 3; ++a) {
      worst = std::max(worst, std::abs(j["positions"][0][k][a].get<double>() - truth[static_cast<std::size_t>(k)][a]));
      worst = std::max(worst, std::abs(j["positions"][1][k][a].get<double>() - truth[static_cast<std::size_t>(frame * joints + k)][a]));
    }
  EXPECT_LT(worst, 0.0005) << "metres";  // the 0.05 cm target is on virtual vertices; joints are within it
  EXPECT_EQ(nlohmann::json::parse(RunTool("sample " + P("w.wclip") + " --count 7").out)["times"].size(), 7u);
  const auto timing = nlohmann::json::parse(RunTool("sample " + P("w.wclip") + " --timing 200").out);
  EXPECT_GT(timing["forward_ns"].get<double>(), 0.0);
  EXPECT_GT(timing["random_ns"].get<double>(), 0.0);
  EXPECT_EQ(RunTool("sample " + P("w.wclip") + " --lod 5").exit_code, 2);
  EXPECT_EQ(RunTool("sample " + P("w.wclip") + " --times 0,x").exit_code, 2);
  EXPECT_EQ(RunTool("sample " + P("in/walk1.bvh")).exit_code, 1);
}

// `wavanim view` refuses what it cannot serve before it binds (the browser tests, web/tests, cover the server).
TEST_F(CodecCli, ViewRefusesMissingAndUnknownFiles) {
  const Result missing = RunTool("view " + P("nothere.bvh") + " --port 0");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.out.find("nothere.bvh"), std::string::npos) << missing.out;
  std::ofstream(P("notes.txt")) << "x";
  const Result unknown = RunTool("view " + P("notes.txt") + " --port 0");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.out.find("does not open '.txt'"), std::string::npos) << unknown.out;
  const Result no_page = RunTool("view " + P("in/walk1.bvh") + " --port 0 --web " + P("in"));
  EXPECT_EQ(no_page.exit_code, 1);
  EXPECT_NE(no_page.out.find("no index.html"), std::string::npos) << no_page.out;
  EXPECT_EQ(RunTool("view --port 70000").exit_code, 2);
}

}  // namespace
}  // namespace wavanim

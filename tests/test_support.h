// Shared helpers of the test suite.
#pragma once

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>
#include <unistd.h>

#include "wavanim/base/error.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/runtime/clip.h"

namespace wavanim::testing {

// The `wavanim` tool (WAVANIM_TOOL) run with `args`, stderr merged into out.
struct ToolResult {
  int exit_code;
  std::string out;
};
#ifdef WAVANIM_TOOL
inline ToolResult RunTool(const std::string& args) {
  FILE* pipe = ::popen((std::string(WAVANIM_TOOL) + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  return {WEXITSTATUS(::pclose(pipe)), out};
}
#endif

// A fixture with a fresh folder for each test, removed after it:
// dir_ and Path("name") inside it.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("wavanim_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

// A whole file as bytes.
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ../shared/data beside the checkout, or $WAVANIM_DATA; empty if absent.
inline std::string DataDir() {
  if (const char* env = std::getenv("WAVANIM_DATA"); env && *env) {
    return std::filesystem::is_directory(env) ? std::string(env) : std::string();
  }
  const std::filesystem::path p = std::filesystem::path(WAVANIM_SOURCE_DIR) / ".." / "shared" / "data";
  return std::filesystem::is_directory(p) ? std::filesystem::weakly_canonical(p).string() : std::string();
}

#define WAVANIM_REQUIRE_DATA(dir)                                                                       \
  const std::string dir = ::wavanim::testing::DataDir();                                                \
  if (dir.empty()) GTEST_SKIP() << "../shared/data not found (set WAVANIM_DATA to the data folder); skipping data test"

// Every file under `folder` (recursively) with extension `ext` (".bvh"), sorted.
inline std::vector<std::string> FilesWithExtension(const std::string& folder, const std::string& ext) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Model-space matrices of every joint at one frame.
inline std::vector<glm::dmat4> ModelMatrices(const Clip& clip, int frame) {
  std::vector<glm::dmat4> m(clip.skeleton->joints.size());
  ComputeModelMatrices(clip, frame, m);
  return m;
}

// Angle (degrees) between two rotation matrices' rotations.
inline double RotationAngleDegrees(const glm::dmat3& a, const glm::dmat3& b) {
  const glm::dmat3 r = glm::transpose(a) * b;
  const double c = std::clamp((r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0, -1.0, 1.0);
  // acos is ill-conditioned near 0: use the skew part for small angles.
  const double s = 0.5 * std::sqrt((r[1][2] - r[2][1]) * (r[1][2] - r[2][1]) + (r[2][0] - r[0][2]) * (r[2][0] - r[0][2]) +
                                   (r[0][1] - r[1][0]) * (r[0][1] - r[1][0]));
  return std::atan2(s, c) * 180.0 / 3.14159265358979323846;
}

// The rotation part of a model matrix without scale.
inline glm::dmat3 RotationPart(const glm::dmat4& m) {
  glm::dmat3 r(m);
  for (int c = 0; c < 3; ++c) r[c] = glm::normalize(r[c]);
  return r;
}

// `s` with the first `from` replaced by `to` (which must occur).
inline std::string ReplaceOnce(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return p == std::string::npos ? s : s.replace(p, from.size(), to);
}

// `load()` must throw ImportError whose message contains `fragment`.
template <typename Load>
void ExpectImportError(Load load, const std::string& fragment) {
  try {
    load();
    ADD_FAILURE() << "no error; expected one containing: " << fragment;
  } catch (const ImportError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace wavanim::testing

// Hostile input, end to end through the `wavanim` tool: each class of
// docs/security.md from a small generated file, run under a memory cap (the
// address-space limit in the plain build; ASan's RSS limit under the
// sanitizers) and a time cap that only a hang reaches. Every case must end in
// a clear one-line error or a correct result, never a crash.
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "test_support.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/import/import.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WAVANIM_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define WAVANIM_TEST_ASAN 1
#endif

namespace wavanim {
namespace {

namespace fs = std::filesystem;

// The tool under a memory cap (MiB), an 8 MiB stack and a 120 s hang guard.
testing::ToolResult RunCapped(const std::string& args, int memory_mib = 1024) {
#ifdef WAVANIM_TEST_ASAN
  const std::string prefix = "ulimit -s 8192; ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}hard_rss_limit_mb=" +
                             std::to_string(memory_mib + 256) + "\" timeout 120 ";
#else
  const std::string prefix = "ulimit -s 8192; ulimit -v " + std::to_string(memory_mib * 1024) + "; timeout 120 ";
#endif
  FILE* pipe = ::popen(("sh -c '" + prefix + WAVANIM_TOOL + " " + args + "' 2>&1").c_str(), "r");
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

class HostileInput : public testing::ScratchDirTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
    return Path(name);
  }
  // Exit 1 with one line that names `file` and contains `fragment`.
  void ExpectError(const testing::ToolResult& r, const std::string& file, const std::string& fragment) const {
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find(fs::path(file).filename().string()), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(fragment), std::string::npos) << r.out;
    EXPECT_LT(r.out.size(), 1000u) << "message too long";
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
};

// A BVH of one root with `channels` ("CHANNELS 0" or 3 rotations), the given Frames and Frame Time lines.
std::string SmallBvh(const std::string& channels, const std::string& frames, const std::string& frame_time, const std::string& values) {
  return "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n" + channels + "\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: " + frames +
         "\nFrame Time: " + frame_time + "\n" + values;
}
const char* kRotations = "CHANNELS 3 Xrotation Yrotation Zrotation";

// An ASF of `bones` bones, a chain (each the child of the one before) or all children of the root.
std::string AsfSkeleton(int bones, bool chain, bool with_dofs) {
  std::string s = ":version 1.10\n:name x\n:units\n  length 0.45\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n"
                  "  position 0 0 0\n  orientation 0 0 0\n:bonedata\n";
  for (int i = 0; i < bones; ++i)
    s += "  begin\n    id " + std::to_string(i + 1) + "\n    name b" + std::to_string(i) +
         "\n    direction 0 1 0\n    length 1\n    axis 0 0 0 XYZ\n" + (with_dofs ? "    dof rx ry rz\n" : "") + "  end\n";
  s += ":hierarchy\n  begin\n";
  if (chain) {
    s += "    root b0\n";
    for (int i = 0; i + 1 < bones; ++i) s += "    b" + std::to_string(i) + " b" + std::to_string(i + 1) + "\n";
  } else {
    s += "    root";
    for (int i = 0; i < bones; ++i) s += " b" + std::to_string(i);
    s += "\n";
  }
  return s + "  end\n";
}

// Class 1: recursion on untrusted depth.
TEST_F(HostileInput, DeeplyNestedGltfJsonIsRefusedBeforeParsing) {
  const std::string f = Write("deep.gltf", "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(20000, '[') +
                                               std::string(20000, ']') + "}");
  ExpectError(RunCapped("inspect " + f), f, "nested deeper than 128");
  ExpectError(RunCapped("convert " + f + " -o " + Path("out.bvh")), f, "nested deeper");
}

TEST_F(HostileInput, DeepSkeletonExportsToGltfAndIsRefusedByTheBvhWriter) {
  const std::string asf = Write("deep.asf", AsfSkeleton(40000, /*chain=*/true, /*with_dofs=*/false));
  const auto glb = RunCapped("convert " + asf + " -o " + Path("deep.glb"));
  EXPECT_EQ(glb.exit_code, 0) << glb.out;
  const auto inspect = RunCapped("inspect " + Path("deep.glb"));
  ASSERT_EQ(inspect.exit_code, 0) << inspect.out.substr(0, 400);
  EXPECT_EQ(nlohmann::json::parse(inspect.out)["joints"], 40001);
  const auto bvh = RunCapped("convert " + asf + " -o " + Path("deep.bvh"));
  EXPECT_EQ(bvh.exit_code, 1) << bvh.out;
  EXPECT_NE(bvh.out.find("deeper than 256"), std::string::npos) << bvh.out;
  EXPECT_FALSE(fs::exists(Path("deep.bvh")));
}

// Class 2: declared counts and rates.
TEST_F(HostileInput, FrameCountsAreCheckedAlsoWithoutChannels) {
  for (const char* frames : {"2147483648", "4294967296", "999999999999", "10000000"}) {
    const std::string f = Write("c0.bvh", SmallBvh("CHANNELS 0", frames, "0.01", ""));
    ExpectError(RunCapped("inspect " + f), f, "over the cap of 1000000 (--max-frames)");
  }
  const std::string f = Write("c0.bvh", SmallBvh("CHANNELS 0", "3", "0.01", ""));
  const auto ok = RunCapped("inspect " + f);
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_EQ(nlohmann::json::parse(ok.out)["frames"], 3);
  ExpectError(RunCapped("inspect " + f + " --max-frames 2"), f, "over the cap of 2");
}

TEST_F(HostileInput, SampleRatesOutsideTheRangeAreRefused) {
  for (const char* frame_time : {"1e-310", "1e-5", "1e300", "2000"}) {
    const std::string f = Write("rate.bvh", SmallBvh(kRotations, "2", frame_time, "0 0 0\n1 2 3\n"));
    ExpectError(RunCapped("inspect " + f), f, "outside [0.001, 10000] Hz");
    ExpectError(RunCapped("bake " + f + " -o " + Path("x.wclip")), f, "outside");
  }
}

// Class 3: memory amplification.
TEST_F(HostileInput, AmcFrameNumbersOnAWideSkeletonHitTheSampleCap) {
  Write("s.asf", AsfSkeleton(1000, /*chain=*/false, /*with_dofs=*/true));
  std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int i = 1; i <= 200000; ++i) amc += std::to_string(i) + "\n";
  const std::string f = Write("s_01.amc", amc);
  ExpectError(RunCapped("inspect " + f, 768), f, "samples");
}

TEST_F(HostileInput, GltfResamplingIsCappedBeforeAllocating) {
  // One track keyed at 480 Hz, another spanning 20 000 s: 9.6 M frames.
  float data[12] = {0.0f, 1.0f / 480, 0.0f, 20000.0f, 0, 0, 0, 1, 0, 0, 0, 1};
  std::string bytes(reinterpret_cast<const char*>(data), sizeof data);
  static const char* kB64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (i + 1 < bytes.size() ? (unsigned char)bytes[i + 1] << 8 : 0) |
                       (i + 2 < bytes.size() ? (unsigned char)bytes[i + 2] : 0);
    b64 += kB64[v >> 18 & 63];
    b64 += kB64[v >> 12 & 63];
    b64 += i + 1 < bytes.size() ? kB64[v >> 6 & 63] : '=';
    b64 += i + 2 < bytes.size() ? kB64[v & 63] : '=';
  }
  const nlohmann::json g = {
      {"asset", {{"version", "2.0"}}},
      {"buffers", {{{"uri", "data:application/octet-stream;base64," + b64}, {"byteLength", 48}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 8}}, {{"buffer", 0}, {"byteOffset", 8}, {"byteLength", 8}},
                       {{"buffer", 0}, {"byteOffset", 16}, {"byteLength", 32}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}},
                     {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}},
                     {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}}}},
      {"nodes", {{{"name", "a"}, {"children", {1}}}, {{"name", "b"}}}},
      {"animations", {{{"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                                     {{"sampler", 1}, {"target", {{"node", 1}, {"path", "rotation"}}}}}},
                       {"samplers", {{{"input", 0}, {"output", 2}, {"interpolation", "STEP"}},
                                     {{"input", 1}, {"output", 2}, {"interpolation", "STEP"}}}}}}}};
  const std::string f = Write("long.gltf", g.dump());
  const auto r = RunCapped("inspect " + f, 512);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("over the cap of 1000000 (--max-frames"), std::string::npos) << r.out;
}

TEST_F(HostileInput, AclNumberArraysCostEightBytesANumber) {
  // 4 M numbers in 8 MB: a node per number (136 bytes) needed 550 MB; packed, 32 MB.
  std::string text = "version = 1\nclip = { name = \"x\" num_samples = 1 sample_rate = 30 error_threshold = 0.01 }\n"
                     "bones = [ { name = \"a\" parent = \"\" } ]\nz = [";
  text.reserve(text.size() + 8'000'010);
  for (int i = 0; i < 4'000'000; ++i) text += "1,";
  text += "]\n";
  const std::string f = Write("big.acl.sjson", text);
  const auto r = RunCapped("inspect " + f, 256);
  ASSERT_EQ(r.exit_code, 0) << r.out.substr(0, 400);
  EXPECT_EQ(nlohmann::json::parse(r.out)["joints"], 1);
}

TEST_F(HostileInput, InputsOverTheSizeCapAreRefusedBeforeReading) {
  const std::string f = Write("big.bvh", SmallBvh(kRotations, "1", "0.01", "0 0 0\n") + std::string(3 << 20, ' '));
  ExpectError(RunCapped("inspect " + f + " --max-input-mb 2"), f, "over the input cap of 2097152 bytes (--max-input-mb)");
}

// Class 4: work linear in the joint count.
TEST_F(HostileInput, SixtyThousandSiblingJointsAreReadAndWrittenAndMoreAreRefused) {
  auto siblings = [](int n) {
    std::string b = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
    for (int i = 0; i < n; ++i) b += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n";
    return b + "}\nMOTION\nFrames: 2\nFrame Time: 0.01\n0 0 0\n1 2 3\n";
  };
  const std::string f = Write("wide.bvh", siblings(60000));
  const auto r = RunCapped("convert " + f + " -o " + Path("wide2.bvh"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto back = RunCapped("inspect " + Path("wide2.bvh"));
  ASSERT_EQ(back.exit_code, 0) << back.out.substr(0, 400);
  EXPECT_EQ(nlohmann::json::parse(back.out)["joints"], 60001);
  EXPECT_EQ(nlohmann::json::parse(back.out)["end_sites"], 60000);
  const std::string g = Write("wider.bvh", siblings(70000));
  ExpectError(RunCapped("inspect " + g), g, "more than 65536 joints (--max-joints)");
}

// Class 5: external files confined to the asset's folder.
TEST_F(HostileInput, GltfBuffersAreReadOnlyInsideTheirFolder) {
  fs::create_directories(Path("asset"));
  Write("secret.txt", std::string(60, 'S'));
  fs::create_symlink(Path("secret.txt"), Path("asset/link.bin"));
  auto gltf = [&](const std::string& uri) {
    const nlohmann::json g = {{"asset", {{"version", "2.0"}}},
                              {"buffers", {{{"uri", uri}, {"byteLength", 60}}}},
                              {"nodes", {{{"name", "a"}}}},
                              {"skins", {{{"joints", {0}}}}}};
    return Write("asset/a.gltf", g.dump());
  };
  for (const std::string& uri : std::vector<std::string>{"../secret.txt", "../../../../../../../.." + Path("secret.txt"), Path("secret.txt"), "link.bin"}) {
    const std::string f = gltf(uri);
    const auto r = RunCapped("convert " + f + " -o " + Path("out.gltf"));
    // tinygltf joins an absolute URI to the folder: then it is not found there.
    ExpectError(r, f, uri.front() == '/' ? "File not found" : "outside the glTF's folder");
    EXPECT_EQ(r.out.find("SSSS"), std::string::npos);
    EXPECT_FALSE(fs::exists(Path("out.gltf"))) << uri;
  }
  const std::string f = gltf("../secret.txt");
  const auto allowed = RunCapped("convert " + f + " -o " + Path("out.gltf") + " --allow-files-under " + dir_.string());
  EXPECT_EQ(allowed.exit_code, 0) << allowed.out;
}

// Class 6: outputs all or nothing.
TEST_F(HostileInput, ABakeWhoseReportCannotBeWrittenLeavesNoAsset) {
  const std::string f = Write("ok.bvh", SmallBvh(kRotations, "3", "0.01", "0 0 0\n1 2 3\n2 4 6\n"));
  const auto r = RunCapped("bake " + f + " -o " + Path("x.wclip") + " --report " + Path("missing/r.json") + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("r.json"), std::string::npos) << r.out;
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_NE(e.path().extension(), ".wclip") << e.path();
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_FALSE(IsOutputTemporary(e.path().filename().string())) << e.path();
}

TEST_F(HostileInput, TemporariesOfDeadProcessesAreRemovedAndSkipped) {
  const std::string f = Write("ok.bvh", SmallBvh(kRotations, "3", "0.01", "0 0 0\n1 2 3\n2 4 6\n"));
  // A pid that cannot be running (above the kernel's pid_max limit of 2^22), and ours (alive).
  const std::string dead = Write(".x.wclip.wavanim-tmp.99999999.0", "partial");
  const std::string live = Write(".y.bvh.wavanim-tmp." + std::to_string(::getpid()) + ".0", "HIERARCHY partial");
  const auto r = RunCapped("bake " + dir_.string() + " -o " + dir_.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(Path("ok.wclip")));
  EXPECT_EQ(r.out.find(".y.bvh"), std::string::npos) << "a temporary was taken as an input: " << r.out;
}

TEST(OutputSet, ASignalRemovesTheTemporaries) {
  const fs::path dir = fs::temp_directory_path() / ("wavanim_signal_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    OutputSet outputs;
    outputs.Add((dir / "a.wclip").string(), "bytes");
    outputs.Add((dir / "b.json").string(), "{}");
    ::raise(SIGTERM);
    ::_exit(3);  // not reached
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_TRUE(fs::is_empty(dir)) << "temporaries left behind";
  fs::remove_all(dir);
}

TEST(OutputSet, NothingIsCommittedUnlessEveryFileWasWritten) {
  const fs::path dir = fs::temp_directory_path() / ("wavanim_outputs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    OutputSet outputs;
    outputs.Add((dir / "a.wclip").string(), "bytes");
    EXPECT_THROW(outputs.Add((dir / "missing" / "b.json").string(), "{}"), Error);
  }
  EXPECT_TRUE(fs::is_empty(dir));
  OutputSet outputs;
  outputs.Add((dir / "a.wclip").string(), "bytes");
  outputs.Add((dir / "b.json").string(), "{}");
  EXPECT_FALSE(fs::exists(dir / "a.wclip"));
  outputs.Commit();
  EXPECT_EQ(testing::Slurp(dir / "a.wclip"), "bytes");
  EXPECT_EQ(testing::Slurp(dir / "b.json"), "{}");
  fs::remove_all(dir);
}

// Class 7: messages.
TEST_F(HostileInput, ALongTokenGivesAShortMessage) {
  const std::string f = Write("tok.bvh", "HIERARCHY\nROOT a\n{\nOFFSET 0 0 " + std::string(1 << 20, 'x') + "\n");
  ExpectError(RunCapped("inspect " + f), f, "expected an OFFSET value");
}

TEST_F(HostileInput, NonUtf8NamesAreAcceptedEverywhere) {
  const std::string f = Write("latin1.bvh", "HIERARCHY\nROOT H\xFC" "fte\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n"
                                            "End Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.01\n0 0 0\n1 2 3\n");
  const auto inspect = RunCapped("inspect " + f);
  ASSERT_EQ(inspect.exit_code, 0) << inspect.out;
  EXPECT_EQ(nlohmann::json::parse(inspect.out)["joint_names"][0], "H\u00FCfte");  // the byte read as Latin-1
  const auto glb = RunCapped("convert " + f + " -o " + Path("l.glb"));
  ASSERT_EQ(glb.exit_code, 0) << glb.out;
  EXPECT_EQ(nlohmann::json::parse(RunCapped("inspect " + Path("l.glb")).out)["joint_names"][0], "H\u00FCfte");
  EXPECT_EQ(RunCapped("bake " + f + " -o " + Path("l.wclip") + " --quiet").exit_code, 0);
  const auto back = RunCapped("export " + Path("l.wclip") + " -o " + Path("l2.bvh"));
  EXPECT_EQ(back.exit_code, 0) << back.out;
  EXPECT_NE(testing::Slurp(Path("l2.bvh")).find("ROOT H\xFC" "fte"), std::string::npos) << "BVH keeps the bytes";
}

TEST_F(HostileInput, ADirectoryOrAnEmptySkeletonIsNotAFile) {
  fs::create_directories(Path("d.bvh"));
  ExpectError(RunCapped("inspect " + Path("d.bvh")), "d.bvh", "is a directory");
  const std::string empty = Write("empty.asf", "");
  ExpectError(RunCapped("inspect " + empty), empty, "not an ASF skeleton");
  Write("t_01.amc", ":DEGREES\n1\nroot 0 0 0 0 0 0\n");
  ExpectError(RunCapped("inspect " + Path("t_01.amc") + " --asf " + dir_.string()), dir_.string(), "is a directory");
}

TEST_F(HostileInput, AByteOrderMarkIsAcceptedInEveryTextFormat) {
  const std::string bom = "\xEF\xBB\xBF";
  const std::string bvh = Write("bom.bvh", bom + SmallBvh(kRotations, "2", "0.01", "0 0 0\n1 2 3\n"));
  EXPECT_EQ(RunCapped("inspect " + bvh).exit_code, 0);
  Write("s.asf", bom + AsfSkeleton(2, true, true));
  const std::string amc = Write("s_01.amc", bom + ":DEGREES\n1\nroot 0 0 0 0 0 0\nb0 1 2 3\nb1 4 5 6\n");
  const auto r = RunCapped("inspect " + amc);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const std::string acl = Write("bom.acl.sjson", bom + "version = 1\nclip = { name = \"x\" num_samples = 1 sample_rate = 30 "
                                                      "error_threshold = 0.01 }\nbones = [ { name = \"a\" parent = \"\" } ]\n");
  EXPECT_EQ(RunCapped("inspect " + acl).exit_code, 0);
}

TEST_F(HostileInput, ALinkLoopInAnInputFolderIsSkipped) {
  fs::create_directories(Path("in/sub"));
  std::string bvh = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                    "JOINT b\n{\nOFFSET 0 10 0\nCHANNELS 3 Zrotation Yrotation Xrotation\nEnd Site\n{\nOFFSET 0 10 0\n}\n}\n}\n"
                    "MOTION\nFrames: 60\nFrame Time: 0.01\n";
  for (int i = 0; i < 60; ++i)
    bvh += "0 90 0 0 0 0 " + std::to_string(i % 7 * 3) + " " + std::to_string(i % 5 * 4) + " " + std::to_string(i % 11) + "\n";
  Write("in/sub/a.bvh", bvh);
  fs::create_directory_symlink(Path("in"), Path("in/sub/loop"));  // a folder loop
  fs::create_symlink(Path("in/x.bvh"), Path("in/y.bvh"));          // a link loop
  fs::create_symlink(Path("in/y.bvh"), Path("in/x.bvh"));
  const auto r = RunCapped("train-prior " + Path("in") + " -o " + Path("p.wprior") + " --components 1 --factors 1 --iterations 2 --fps 100");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("1 clips"), std::string::npos) << r.out;
  const auto e = RunCapped("eval-prior " + Path("p.wprior") + " " + Path("in"));
  EXPECT_EQ(e.exit_code, 0) << e.out;
}

#ifndef WAVANIM_TEST_ASAN
// Under ASan an allocation failure is ASan's report; in the shipped build it is a message.
TEST_F(HostileInput, RunningOutOfMemoryIsAMessageNotAnExceptionName) {
  Write("s.asf", AsfSkeleton(1000, false, true));
  std::string amc = ":DEGREES\n";
  for (int i = 1; i <= 20000; ++i) amc += std::to_string(i) + "\n";
  const std::string f = Write("s_01.amc", amc);
  const auto r = RunCapped("inspect " + f, 96);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("out of memory"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("bad_alloc"), std::string::npos) << r.out;
}
#endif

}  // namespace
}  // namespace wavanim

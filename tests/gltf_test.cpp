// glTF reader and writer: round trips, the three interpolations, and bad files.
#include <gtest/gtest.h>

#include <cstring>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/export/gltf.h"
#include "wavanim/bake/import/gltf.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim {
namespace {

std::string Base64(const std::vector<float>& values) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes(values.size() * 4, '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

// Two nodes a -> b. Keys at t = 0, 0.5, 1:
//   b translation, STEP:        (0,0,0), (1,0,0), (2,0,0)
//   b scale, LINEAR:            (1,1,1), (3,1,1), (1,1,1)
//   a rotation, CUBICSPLINE:    identity, 90 deg about z, identity; zero tangents
std::string TwoNodeGltf(const std::string& nodes_json = "", const std::string& step_interpolation = "STEP") {
  const float c = std::sqrt(0.5f);
  std::vector<float> data = {0.0f, 0.5f, 1.0f,                                   // times: 0..11 bytes
                             0, 0, 0, 1, 0, 0, 2, 0, 0,                          // translation: 12..47
                             1, 1, 1, 3, 1, 1, 1, 1, 1,                          // scale: 48..83
                             0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,                 // rot key 0: in, value, out
                             0, 0, 0, 0, 0, 0, c, c, 0, 0, 0, 0,                 // key 1
                             0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};                // key 2: 84..227
  const std::string nodes = nodes_json.empty()
                                ? R"([{"name":"a","children":[1]},{"name":"b","translation":[0,1,0]}])"
                                : nodes_json;
  return std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":)") + nodes +
         R"(,"buffers":[{"byteLength":)" + std::to_string(data.size() * 4) +
         R"(,"uri":"data:application/octet-stream;base64,)" + Base64(data) + R"("}],
  "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":12},{"buffer":0,"byteOffset":12,"byteLength":36},
                 {"buffer":0,"byteOffset":48,"byteLength":36},{"buffer":0,"byteOffset":84,"byteLength":144}],
  "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"SCALAR","min":[0],"max":[1]},
               {"bufferView":1,"componentType":5126,"count":3,"type":"VEC3"},
               {"bufferView":2,"componentType":5126,"count":3,"type":"VEC3"},
               {"bufferView":3,"componentType":5126,"count":9,"type":"VEC4"}],
  "animations":[{"name":"test","samplers":[{"input":0,"output":1,"interpolation":")" + step_interpolation + R"("},
                                           {"input":0,"output":2,"interpolation":"LINEAR"},
                                           {"input":0,"output":3,"interpolation":"CUBICSPLINE"}],
                 "channels":[{"sampler":0,"target":{"node":1,"path":"translation"}},
                             {"sampler":1,"target":{"node":1,"path":"scale"}},
                             {"sampler":2,"target":{"node":0,"path":"rotation"}}]}]})";
}

TEST(Gltf, SamplesStepLinearAndCubicSpline) {
  ImportOptions options;
  options.gltf_sample_rate = 4;  // t = 0, 0.25, 0.5, 0.75, 1
  const ImportedClip c = ImportGltf(TwoNodeGltf(), "two.gltf", false, options);
  ASSERT_EQ(c.clip.frame_count, 5);
  EXPECT_EQ(c.source.animation_name, "test");
  std::vector<TransformT<double>> local(2);
  ClipFrameLocalPose<double>(c.clip, 1, std::span(local));  // t = 0.25
  EXPECT_NEAR(local[1].translation.x, 0.0, 1e-7);           // STEP holds key 0
  EXPECT_NEAR(local[1].scale.x, 2.0, 1e-6);                 // LINEAR halfway
  // Hermite with zero tangents at s = 0.5: h01 = 0.5, so the raw quaternion is
  // 0.5 * (0,0,0,1) + 0.5 * (0,0,c,c), normalised: a rotation of 45 deg about z.
  const double angle = 2.0 * std::acos(std::min(1.0, std::abs(local[0].rotation.w)));
  EXPECT_NEAR(angle, std::numbers::pi / 4, 1e-5);
  ClipFrameLocalPose<double>(c.clip, 2, std::span(local));  // t = 0.5: the keys exactly
  EXPECT_NEAR(local[1].translation.x, 1.0, 1e-7);
  EXPECT_NEAR(local[1].translation.y, 0.0, 1e-7);  // the channel replaces the whole vector, rest y = 1 included
  EXPECT_NEAR(local[1].scale.x, 3.0, 1e-6);
}

TEST(Gltf, DefaultRateIsTheDensestKeyRate) {
  const ImportedClip c = ImportGltf(TwoNodeGltf(), "two.gltf", false);
  EXPECT_DOUBLE_EQ(c.clip.sample_rate, 2.0);
  EXPECT_EQ(c.clip.frame_count, 3);
}

TEST(Gltf, SyntheticWalkRoundTripsThroughGlbAndGltf) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 120});
  for (const bool binary : {true, false}) {
    const std::string bytes = ExportGltf(walk, binary);
    const ImportedClip back = ImportGltf(bytes, binary ? "w.glb" : "w.gltf", binary);
    ASSERT_EQ(back.clip.frame_count, walk.clip.frame_count);
    EXPECT_DOUBLE_EQ(back.clip.sample_rate, walk.clip.sample_rate);
    const ErrorReport r = MeasureError(walk.clip, back.clip);
    EXPECT_LT(r.max_joint_error_cm, 1e-3) << (binary ? "glb" : "gltf");
    EXPECT_LT(r.max_virtual_vertex_error_cm, 1e-3);
  }
}

TEST(Gltf, EventsRoundTripThroughTheAnimationsExtrasAndBadOnesAreRefused) {
  ImportedClip walk = MakeSyntheticWalk();
  walk.events = {{0.25, "footstep", ClipEventKind::kEvent}, {1.0, "foot_down_l", ClipEventKind::kSyncMarker}};
  const std::string bytes = ExportGltf(walk, false);
  const ImportedClip back = ImportGltf(bytes, "w.gltf", false);
  ASSERT_EQ(back.events.size(), 2u);
  EXPECT_EQ(back.events[0].name, "footstep");
  EXPECT_NEAR(back.events[0].time, 0.25, 1e-9);
  EXPECT_EQ(back.events[1].kind, ClipEventKind::kSyncMarker);
  // A time past the animation's end names the field.
  walk.events.push_back({99.0, "late", ClipEventKind::kEvent});
  const std::string late = ExportGltf(walk, false);
  try {
    ImportGltf(late, "w.gltf", false);
    ADD_FAILURE() << "a late event was accepted";
  } catch (const ImportError& e) {
    EXPECT_NE(std::string(e.what()).find("w.gltf:animations[0].extras.events[2].time"), std::string::npos) << e.what();
  }
}

TEST(Gltf, EveryShortClipLengthRoundTrips) {
  // Sample times near the last key (float vs double) once read past the key
  // arrays (found by the fuzzer under AddressSanitizer): every length 1..40.
  for (int frames = 1; frames <= 40; ++frames) {
    const ImportedClip walk = MakeSyntheticWalk({.frames = frames, .sample_rate = 120.0 - frames});
    const ImportedClip back = ImportGltf(ExportGltf(walk, true), "w.glb", true);
    ASSERT_EQ(back.clip.frame_count, frames);
    EXPECT_LT(MeasureError(walk.clip, back.clip).max_joint_error_cm, 1e-3) << frames;
  }
}

TEST(Gltf, ExportIsDeterministic) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 50});
  EXPECT_EQ(ExportGltf(walk, true), ExportGltf(walk, true));
  const ImportedClip c = ImportGltf(TwoNodeGltf(), "two.gltf", false);
  EXPECT_EQ(ExportGltf(c, false), ExportGltf(c, false));
}

TEST(Gltf, ReExportOntoTheSourceKeepsNodesAndAnimationTargets) {
  const ImportedClip c = ImportGltf(TwoNodeGltf(), "two.gltf", false);
  const std::string bytes = ExportGltf(c, true);
  const ImportedClip back = ImportGltf(bytes, "two.glb", true);
  EXPECT_EQ(back.source.gltf_nodes, c.source.gltf_nodes);
  const ErrorReport r = MeasureError(c.clip, back.clip);
  EXPECT_LT(r.max_joint_error_cm, 1e-4);
}

void ExpectError(const std::string& json, const std::string& fragment) {
  testing::ExpectImportError([&] { ImportGltf(json, "bad.gltf", false); }, fragment);
  testing::ExpectImportError([&] { ImportGltf(json, "bad.gltf", false); }, "bad.gltf");
}

TEST(Gltf, BadFilesGiveErrorsWithJsonPaths) {
  ExpectError(TwoNodeGltf(R"([{"name":"a","children":[1]},{"name":"b","children":[0]}])"), "cycle");
  ExpectError(TwoNodeGltf(R"([{"name":"a","children":[7]},{"name":"b"}])"), "nodes[0].children[0]: node index 7 out of range");
  ExpectError(TwoNodeGltf(R"([{"name":"a","children":[1]},{"name":"b","children":[1]}])"), "own child");
  ExpectError(TwoNodeGltf(R"([{"name":"a","children":[1]},{"name":"b"},{"children":[1]}])"), "two parents");
  ExpectError(TwoNodeGltf("", "SMOOTH"), "unknown interpolation 'SMOOTH'");
  std::string overflow = TwoNodeGltf();
  overflow.replace(overflow.find(R"("count":9)"), 9, R"("count":99)");
  ExpectError(overflow, "accessors[3]");
  std::string wrong_type = TwoNodeGltf();
  wrong_type.replace(wrong_type.find(R"("count":9,"type":"VEC4")"), 23, R"("count":9,"type":"VEC3")");
  ExpectError(wrong_type, "expected 4 components");
  ExpectError("{not json", "bad.gltf");
  ExpectError(R"({"asset":{"version":"2.0"},"nodes":[{"name":"lonely"}]})", "nothing to import");
}

TEST(Gltf, TruncatedFilesNeverCrash) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 4});
  const std::string glb = ExportGltf(walk, true);
  for (std::size_t cut = 0; cut < glb.size(); cut += 97) {
    EXPECT_THROW(ImportGltf(glb.substr(0, cut), "cut.glb", true), ImportError) << cut;
  }
  const std::string json = TwoNodeGltf();
  for (std::size_t cut = 0; cut + 1 < json.size(); cut += 7) {
    EXPECT_THROW(ImportGltf(json.substr(0, cut), "cut.gltf", false), ImportError) << cut;
  }
}

}  // namespace
}  // namespace wavanim

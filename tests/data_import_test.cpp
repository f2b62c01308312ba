// Every file in ../shared/data imports; BVH files round-trip; glTF samples
// match tinygltf's own node data at the key times. Skipped without the data.
#include <gtest/gtest.h>

#include <cstdio>

#include <tiny_gltf.h>

#include "test_support.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/export/gltf.h"
#include "wavanim/bake/import/acl_sjson.h"
#include "wavanim/bake/import/asf_amc.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/import/gltf.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim {
namespace {

TEST(DataImport, EveryBvhRoundTripsWithin1e4Centimetres) {
  WAVANIM_REQUIRE_DATA(data);
  const auto files = testing::FilesWithExtension(data, ".bvh");
  ASSERT_GE(files.size(), 55u);
  double worst = 0;
  for (const std::string& file : files) {
    const ImportedClip a = ImportBvhFile(file);
    const std::string text = ExportBvh(a);
    ImportOptions same_unit;
    same_unit.unit_in_metres = a.source.unit_in_metres;
    const ImportedClip b = ImportBvh(text, file + " (re-exported)", same_unit);
    ASSERT_EQ(a.clip.frame_count, b.clip.frame_count) << file;
    const ErrorReport r = MeasureError(a.clip, b.clip);
    EXPECT_LE(r.max_joint_error_cm, 1e-4) << file;
    worst = std::max(worst, r.max_joint_error_cm);
    // Without --unit the re-exported file gets the same unit guess.
    EXPECT_EQ(ImportBvh(text, "x.bvh").source.unit_name, a.source.unit_name) << file;
  }
  std::printf("%zu BVH files round-trip; worst joint position difference %.3g cm\n", files.size(), worst);
}

TEST(DataImport, CmuBvhUnitsAreGuessedRight) {
  WAVANIM_REQUIRE_DATA(data);
  for (const std::string& file : testing::FilesWithExtension(data + "/cmu/mb2010", ".bvh"))
    EXPECT_EQ(ImportBvhFile(file).source.unit_name, "asf-unit") << file;
  // The Daz-friendly files (43 joints: hip, abdomen, ...) are in centimetres;
  // subject 16 in that folder is an ASF-style conversion (lhipjoint, lfemur,
  // ...) in ASF units.
  for (const std::string& file : testing::FilesWithExtension(data + "/cmu/daz", ".bvh")) {
    const ImportedClip c = ImportBvhFile(file);
    EXPECT_EQ(c.source.unit_name, c.clip.skeleton->FindJoint("abdomen") >= 0 ? "cm" : "asf-unit") << file;
  }
}

TEST(DataImport, EveryAsfAmcLoads) {
  WAVANIM_REQUIRE_DATA(data);
  const auto files = testing::FilesWithExtension(data + "/cmu-amc", ".amc");
  ASSERT_GE(files.size(), 41u);
  for (const std::string& file : files) {
    const ImportedClip c = ImportAmcFile(file);
    // Independent count: lines holding only a frame number.
    const std::string text = ReadFileBytes(file);
    int numbers = 0;
    std::size_t start = 0;
    while (start < text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      std::string line = text.substr(start, end - start);
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      numbers += !line.empty() && line.find_first_not_of("0123456789") == std::string::npos;
      start = end + 1;
    }
    EXPECT_EQ(c.clip.frame_count, numbers) << file;
    EXPECT_EQ(c.clip.skeleton->channel_count(), 62) << file;
    EXPECT_EQ(c.clip.skeleton->joint_count(), 31) << file;
    EXPECT_EQ(c.clip.Validate(), "") << file;
  }
  for (const std::string& file : testing::FilesWithExtension(data + "/cmu-amc", ".asf"))
    EXPECT_EQ(ImportAsfFile(file).clip.frame_count, 1) << file;
}

TEST(DataImport, EveryAclClipLoads) {
  WAVANIM_REQUIRE_DATA(data);
  const auto files = testing::FilesWithExtension(data + "/acl-cmu", ".sjson");
  ASSERT_EQ(files.size(), 17u);
  for (const std::string& file : files) {
    const ImportedClip c = ImportAclSjsonFile(file);
    EXPECT_EQ(c.clip.skeleton->joint_count(), 44) << file;
    EXPECT_DOUBLE_EQ(c.clip.sample_rate, 24.0) << file;
    EXPECT_TRUE(c.source.acl_error_threshold_cm.has_value()) << file;
  }
  EXPECT_EQ(ImportAclSjsonFile(data + "/acl-cmu/104_30.acl.sjson").clip.frame_count, 273);
}

// tinygltf's view of a node's local transform (matrix, or T * R * S).
glm::dmat4 NodeMatrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[c * 4 + r];
    return m;
  }
  TransformT<double> x;
  if (node.translation.size() == 3) x.translation = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.rotation.size() == 4) x.rotation = glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
  if (node.scale.size() == 3) x.scale = {node.scale[0], node.scale[1], node.scale[2]};
  return ToMatrix(x);
}

// Reads float accessor data directly (the samples use float accessors only).
std::vector<float> Floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[accessor];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const int n = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const std::size_t stride = v.byteStride ? v.byteStride : 4 * n;
  std::vector<float> out;
  for (std::size_t e = 0; e < a.count; ++e) {
    const unsigned char* p = m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset + e * stride;
    for (int c = 0; c < n; ++c) {
      float f;
      std::memcpy(&f, p + 4 * c, 4);
      out.push_back(f);
    }
  }
  return out;
}

TEST(DataImport, GltfJointTransformsMatchTinygltfAtKeyTimes) {
  WAVANIM_REQUIRE_DATA(data);
  auto files = testing::FilesWithExtension(data + "/gltf", ".glb");
  for (const auto& f : testing::FilesWithExtension(data + "/gltf", ".gltf")) files.push_back(f);
  ASSERT_EQ(files.size(), 5u);
  for (const std::string& file : files) {
    const ImportedClip c = ImportGltfFile(file);
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                             void*) { return true; },
                          nullptr);
    std::string err, warn;
    const bool binary = file.size() > 4 && file.substr(file.size() - 4) == ".glb";
    ASSERT_TRUE(binary ? loader.LoadBinaryFromFile(&model, &err, &warn, file) : loader.LoadASCIIFromFile(&model, &err, &warn, file))
        << err;
    const Skeleton& s = *c.clip.skeleton;
    ASSERT_EQ(c.source.gltf_nodes.size(), s.joints.size());
    // Rest transforms are the nodes' own.
    for (int j = 0; j < s.joint_count(); ++j) {
      const glm::dmat4 expected = NodeMatrix(model.nodes[c.source.gltf_nodes[j]]);
      TransformT<double> rest{glm::dquat(s.joints[j].rest.rotation), glm::dvec3(s.joints[j].rest.translation),
                              glm::dvec3(s.joints[j].rest.scale)};
      const glm::dmat4 actual = ToMatrix(rest);
      for (int col = 0; col < 4; ++col)
        for (int r = 0; r < 4; ++r) ASSERT_NEAR(actual[col][r], expected[col][r], 1e-5) << file << " joint " << s.joints[j].name;
    }
    // Animated values at every key time that lies on the sample grid.
    const tinygltf::Animation& anim = model.animations[0];
    std::vector<int> joint_of_node(model.nodes.size(), -1);
    for (int j = 0; j < s.joint_count(); ++j) joint_of_node[c.source.gltf_nodes[j]] = j;
    double start = 1e30;
    for (const auto& sampler : anim.samplers) start = std::min<double>(start, Floats(model, sampler.input).front());
    std::vector<TransformT<double>> local(s.joints.size());
    int compared = 0;
    for (const auto& ch : anim.channels) {
      const auto& sampler = anim.samplers[ch.sampler];
      const auto times = Floats(model, sampler.input);
      const auto values = Floats(model, sampler.output);
      const int joint = joint_of_node[ch.target_node];
      ASSERT_GE(joint, 0);
      const int n = ch.target_path == "rotation" ? 4 : 3;
      const int stride = sampler.interpolation == "CUBICSPLINE" ? 3 : 1;
      for (std::size_t k = 0; k < times.size(); ++k) {
        const double frame = (times[k] - start) * c.clip.sample_rate;
        const int f = static_cast<int>(std::lround(frame));
        if (std::abs(frame - f) > 1e-3 || f < 0 || f >= c.clip.frame_count) continue;
        ClipFrameLocalPose<double>(c.clip, f, std::span(local));
        const float* v = &values[(k * stride + (stride == 3 ? 1 : 0)) * n];
        if (ch.target_path == "rotation") {
          glm::dquat q(v[3], v[0], v[1], v[2]);
          EXPECT_NEAR(std::abs(glm::dot(glm::normalize(q), local[joint].rotation)), 1.0, 1e-5) << file << " key " << k;
        } else {
          const glm::dvec3 expected(v[0], v[1], v[2]);
          const glm::dvec3 actual = ch.target_path == "translation" ? local[joint].translation : local[joint].scale;
          EXPECT_NEAR(glm::length(expected - actual), 0.0, 1e-5 * (1 + glm::length(expected))) << file << " key " << k;
        }
        ++compared;
      }
    }
    EXPECT_GT(compared, 0) << file;
    std::printf("%s: %d joints, %d frames at %g Hz, %d key values compared\n", file.c_str(), s.joint_count(),
                c.clip.frame_count, c.clip.sample_rate, compared);
  }
}

TEST(DataImport, GltfExportKeepsTheMeshSkinAndImages) {
  WAVANIM_REQUIRE_DATA(data);
  for (const std::string& file : testing::FilesWithExtension(data + "/gltf", ".glb")) {
    const ImportedClip c = ImportGltfFile(file);
    const std::string bytes = ExportGltf(c, true);
    tinygltf::Model original, exported;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                             void*) { return true; },
                          nullptr);
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&original, &err, &warn, file)) << err;
    ASSERT_TRUE(loader.LoadBinaryFromMemory(&exported, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                            static_cast<unsigned>(bytes.size())))
        << file << ": " << err;
    EXPECT_EQ(exported.meshes.size(), original.meshes.size()) << file;
    EXPECT_EQ(exported.skins.size(), original.skins.size()) << file;
    EXPECT_EQ(exported.images.size(), original.images.size()) << file;
    EXPECT_EQ(exported.animations.size(), 1u) << file;
    for (std::size_t i = 0; i < original.images.size(); ++i) {
      EXPECT_EQ(exported.images[i].bufferView >= 0, original.images[i].bufferView >= 0) << file;
      if (original.images[i].bufferView >= 0) {
        const auto& ov = original.bufferViews[original.images[i].bufferView];
        const auto& ev = exported.bufferViews[exported.images[i].bufferView];
        EXPECT_EQ(ov.byteLength, ev.byteLength);
        EXPECT_TRUE(std::equal(original.buffers[ov.buffer].data.begin() + ov.byteOffset,
                               original.buffers[ov.buffer].data.begin() + ov.byteOffset + ov.byteLength,
                               exported.buffers[ev.buffer].data.begin() + ev.byteOffset))
            << file << ": image bytes differ";
      }
    }
    const ImportedClip back = ImportGltf(bytes, file + " (re-exported)", true);
    const ErrorReport r = MeasureError(c.clip, back.clip);
    EXPECT_LT(r.max_joint_error_cm, 1e-3) << file;
  }
}

TEST(DataImport, AmcConvertsToBvhAndGltf) {
  WAVANIM_REQUIRE_DATA(data);
  const ImportedClip amc = ImportAmcFile(data + "/cmu-amc/02/02_01.amc");
  ImportOptions same_unit;
  same_unit.unit_in_metres = amc.source.unit_in_metres;
  const ImportedClip bvh = ImportBvh(ExportBvh(amc), "02_01.bvh", same_unit);
  // ASF axis frames become plain Euler angles: same poses, within float rounding.
  ErrorReport r = MeasureError(amc.clip, bvh.clip);
  EXPECT_LT(r.max_joint_error_cm, 1e-3);
  EXPECT_EQ(ImportBvh(ExportBvh(amc), "02_01.bvh").source.unit_name, "asf-unit");
  const ImportedClip glb = ImportGltf(ExportGltf(amc, true), "02_01.glb", true);
  r = MeasureError(amc.clip, glb.clip);
  EXPECT_LT(r.max_joint_error_cm, 1e-3);
}

}  // namespace
}  // namespace wavanim

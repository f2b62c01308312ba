// FBX through Assimp on the real files of ../shared/data/fbx (skips without
// it): every file imports, and every joint sits where Assimp's own
// evaluation of the node hierarchy puts its node, at every frame (the key
// times of uniformly keyed takes), to 1e-4 cm where nothing limits it: the
// float channels of far-from-origin skeletons and the shear of unevenly
// scaled parents, which translation-rotation-scale joints drop, set the
// bound of the others (docs/formats.md#fbx).
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "test_support.h"
#include "wavanim/bake/import/assimp_scene.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/ik/fk_jacobian.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include <glm/gtc/matrix_transform.hpp>

namespace wavanim {
namespace {

const char* const kFiles[] = {"ozz/walk.fbx",
                              "ozz/run.fbx",
                              "ozz/skeleton.fbx",
                              "ufbx/maya_kenney_character_7700_binary.fbx",
                              "ufbx/blender_293_barbarian_7400_binary.fbx",
                              "ufbx/maya_game_sausage_7500_ascii_wiggle.fbx",
                              "ufbx/maya_game_sausage_7500_binary_wiggle.fbx",
                              "heaps/Model.FBX",
                              "assimp/huesitos.fbx",
                              "assimp/animation_with_skeleton.fbx"};

// A key track at time t (ticks), as Assimp evaluates one (its
// Interpolator: lerp, and aiQuaternion::Interpolate's slerp), in double:
// between the neighbouring keys, the nearest key outside them.
aiVector3t<double> Lerp(const aiVector3t<double>& a, const aiVector3t<double>& b, double s) { return a + (b - a) * s; }
aiQuaterniont<double> Lerp(const aiQuaterniont<double>& a, const aiQuaterniont<double>& b, double s) {
  aiQuaterniont<double> out;
  aiQuaterniont<double>::Interpolate(out, a, b, s);
  return out.Normalize();
}
aiVector3t<double> ToDouble(const aiVector3D& v) { return {v.x, v.y, v.z}; }
aiQuaterniont<double> ToDouble(const aiQuaternion& q) { return {q.w, q.x, q.y, q.z}; }

template <typename Key>
auto AssimpSample(const Key* keys, unsigned n, double t) {
  auto value = [&](unsigned k) { return ToDouble(keys[k].mValue); };
  if (t <= keys[0].mTime) return value(0);
  if (t >= keys[n - 1].mTime) return value(n - 1);
  unsigned k = 0;
  while (k + 1 < n && keys[k + 1].mTime <= t) ++k;
  const double span = keys[k + 1].mTime - keys[k].mTime;
  return Lerp(value(k), value(k + 1), span > 0 ? (t - keys[k].mTime) / span : 0.0);
}

using Matrix = aiMatrix4x4t<double>;

// World positions (the file's units and axes) of every node at time t, by
// Assimp's node transforms and keys, composed in double.
std::map<std::string, aiVector3t<double>> AssimpWorldPositions(const aiScene& scene, const aiAnimation* animation, double ticks) {
  std::map<std::string, const aiNodeAnim*> channel;
  if (animation)
    for (unsigned c = 0; c < animation->mNumChannels; ++c) channel[animation->mChannels[c]->mNodeName.C_Str()] = animation->mChannels[c];
  std::map<std::string, aiVector3t<double>> out;
  std::function<void(const aiNode*, const Matrix&)> walk = [&](const aiNode* n, const Matrix& above) {
    const aiMatrix4x4& m = n->mTransformation;
    Matrix local(m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4);
    if (const auto it = channel.find(n->mName.C_Str()); it != channel.end()) {
      aiVector3t<double> scale, position;
      aiQuaterniont<double> rotation;
      local.Decompose(scale, rotation, position);
      const aiNodeAnim* a = it->second;
      if (a->mNumPositionKeys) position = AssimpSample(a->mPositionKeys, a->mNumPositionKeys, ticks);
      if (a->mNumRotationKeys) rotation = AssimpSample(a->mRotationKeys, a->mNumRotationKeys, ticks);
      if (a->mNumScalingKeys) scale = AssimpSample(a->mScalingKeys, a->mNumScalingKeys, ticks);
      local = Matrix(scale, rotation, position);
    }
    const Matrix world = above * local;
    out.emplace(n->mName.C_Str(), aiVector3t<double>(world.a4, world.b4, world.c4));
    for (unsigned c = 0; c < n->mNumChildren; ++c) walk(n->mChildren[c], world);
  };
  walk(scene.mRootNode, Matrix());
  return out;
}

double Meta(const aiScene& scene, const char* key, double fallback) {
  for (unsigned i = 0; scene.mMetaData && i < scene.mMetaData->mNumProperties; ++i)
    if (std::string(scene.mMetaData->mKeys[i].C_Str()) == key) {
      const aiMetadataEntry& e = scene.mMetaData->mValues[i];
      if (e.mType == AI_INT32) return *static_cast<const int*>(e.mData);
      if (e.mType == AI_FLOAT) return *static_cast<const float*>(e.mData);
      if (e.mType == AI_DOUBLE) return *static_cast<const double*>(e.mData);
    }
  return fallback;
}

TEST(DataFbx, EveryJointIsWhereAssimpPutsItsNodeAtEveryFrame) {
  WAVANIM_REQUIRE_DATA(data);
  for (const char* name : kFiles) {
    SCOPED_TRACE(name);
    const std::string path = data + "/fbx/" + name;
    const ImportedClip clip = ImportClip(path);
    ASSERT_GT(clip.clip.skeleton->joint_count(), 2);
    ASSERT_GE(clip.clip.frame_count, 1);
    Assimp::Importer importer;
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
    const aiScene* scene = importer.ReadFile(path, 0);
    ASSERT_NE(scene, nullptr);
    const aiAnimation* animation = scene->mNumAnimations ? scene->mAnimations[0] : nullptr;
    // The file's axes onto Y up (the importer's documented conversion), its unit onto metres.
    const int up = static_cast<int>(Meta(*scene, "UpAxis", 1)), front = static_cast<int>(Meta(*scene, "FrontAxis", 2)),
              coord = static_cast<int>(Meta(*scene, "CoordAxis", 0));
    const double up_sign = Meta(*scene, "UpAxisSign", 1), front_sign = Meta(*scene, "FrontAxisSign", 1), coord_sign = Meta(*scene, "CoordAxisSign", 1);
    const double metres = Meta(*scene, "UnitScaleFactor", 1) / 100.0;
    auto convert = [&](const aiVector3t<double>& p) {
      return glm::dvec3(coord_sign * p[coord], up_sign * p[up], front_sign * p[front]) * metres;
    };
    double start_ticks = 1e300;
    if (animation)
      for (unsigned c = 0; c < animation->mNumChannels; ++c) {
        const aiNodeAnim* a = animation->mChannels[c];
        if (a->mNumPositionKeys) start_ticks = std::min(start_ticks, a->mPositionKeys[0].mTime);
        if (a->mNumRotationKeys) start_ticks = std::min(start_ticks, a->mRotationKeys[0].mTime);
        if (a->mNumScalingKeys) start_ticks = std::min(start_ticks, a->mScalingKeys[0].mTime);
      }
    if (!animation || start_ticks > 1e299) start_ticks = 0.0;
    const double tps = animation && animation->mTicksPerSecond > 0 ? animation->mTicksPerSecond : 25.0;
    FkJacobian fk(*clip.clip.skeleton);
    double worst = 0.0, extent = 0.0;
    std::string worst_where;
    for (int f = 0; f < clip.clip.frame_count; ++f) {
      fk.SetPose(clip.clip.FrameValues(f));
      const auto world = AssimpWorldPositions(*scene, animation, start_ticks + f / clip.clip.sample_rate * tps);
      for (int j = 0; j < clip.clip.skeleton->joint_count(); ++j) {
        const auto it = world.find(clip.clip.skeleton->joints[j].name);
        ASSERT_NE(it, world.end()) << clip.clip.skeleton->joints[j].name;
        const double miss = glm::length(fk.PointPosition(j) - convert(it->second));
        extent = std::max(extent, glm::length(convert(it->second)));
        if (miss > worst) worst = miss, worst_where = clip.clip.skeleton->joints[j].name + " frame " + std::to_string(f);
      }
    }
    // A joint with children scaled unevenly: its descendants' transforms
    // shear, which model transforms of translation, rotation and scale (the
    // runtime's) drop (docs/formats.md#fbx): a looser bound there.
    const Skeleton& s = *clip.clip.skeleton;
    std::vector<bool> has_children(static_cast<std::size_t>(s.joint_count()), false);
    for (const Joint& j : s.joints)
      if (j.parent >= 0) has_children[static_cast<std::size_t>(j.parent)] = true;
    double uneven = 0.0;  // the largest max/min - 1 of a parent joint's scale
    for (int f = 0; f < clip.clip.frame_count; ++f) {
      std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count()));
      ClipFrameLocalPose<double>(clip.clip, f, local);
      for (int j = 0; j < s.joint_count(); ++j) {
        const glm::dvec3 sc = glm::abs(local[static_cast<std::size_t>(j)].scale);
        if (has_children[static_cast<std::size_t>(j)]) uneven = std::max(uneven, std::max({sc.x, sc.y, sc.z}) / std::min({sc.x, sc.y, sc.z}) - 1.0);
      }
    }
    std::printf("%s: %d joints, %d frames at %g Hz, worst joint %.2e cm (%s), parents' scale uneven by %.1e, farthest joint %.2f m\n", name,
                s.joint_count(), clip.clip.frame_count, clip.clip.sample_rate, worst * 100.0, worst_where.c_str(), uneven, extent);
    // 1e-4 cm, plus what float channels hold at that distance from the
    // origin (1e-7 of it) and the shear an uneven parent scale gives a lever
    // of that length (2 uneven extent).
    EXPECT_LT(worst, 1e-6 + (1e-7 + 2.0 * uneven) * extent) << worst_where;
  }
}

TEST(DataFbx, TakesAreListedAndChosenByNameOrIndex) {
  WAVANIM_REQUIRE_DATA(data);
  const std::string path = data + "/fbx/ozz/walk.fbx";
  const std::vector<std::string> takes = AssimpAnimationNames(path);
  ASSERT_EQ(takes.size(), 1u);
  EXPECT_EQ(takes[0], "walk");
  ImportOptions by_index;
  by_index.gltf_animation = "0";
  EXPECT_EQ(ImportClip(path, by_index).source.animation_name, "walk");
  ImportOptions missing;
  missing.gltf_animation = "jump";
  try {
    ImportClip(path, missing);
    FAIL() << "no error";
  } catch (const ImportError& e) {
    EXPECT_NE(std::string(e.what()).find("no take named 'jump'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("walk.fbx"), std::string::npos) << e.what();
  }
}

// A real file cut short, at several lengths: an ImportError naming the file
// (Assimp's own message, or its reader process's death), never a crash.
TEST(DataFbx, ATruncatedFileIsRefusedNamingIt) {
  WAVANIM_REQUIRE_DATA(data);
  const std::string bytes = ReadFileBytes(data + "/fbx/ozz/walk.fbx");
  for (const double fraction : {0.02, 0.3, 0.6, 0.95}) {
    const std::string cut = bytes.substr(0, static_cast<std::size_t>(fraction * static_cast<double>(bytes.size())));
    try {
      const ImportedClip clip = ImportAssimpScene(cut, "cut.fbx", "fbx");
      // Assimp may read a prefix as a smaller scene: then it is a valid clip.
      EXPECT_EQ(clip.clip.Validate(), "") << fraction;
    } catch (const ImportError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.fbx"), std::string::npos) << e.what();
    }
  }
}

// The OBJ vertices (cm, the file's axes: both Maya files are Y up).
std::vector<glm::dvec3> ReadObjVertices(const std::string& path) {
  std::vector<glm::dvec3> out;
  std::istringstream in(ReadFileBytes(path));
  for (std::string line; std::getline(in, line);)
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      glm::dvec3 p;
      v >> p.x >> p.y >> p.z;
      out.push_back(p);
    }
  return out;
}

// Skinned through the imported skeleton at a frame, the mesh of ufbx's Maya
// character lands on Maya's own deformed mesh at that frame (the .obj beside
// it): every skinned vertex is within 1e-3 cm of a vertex of the OBJ, and
// every OBJ vertex within 1e-3 cm of a skinned one. (The tube's OBJs match
// no frame, 1.7 cm at best: docs/formats.md#fbx.)
TEST(DataFbx, SkinnedMeshesMatchTheAuthoringToolsDeformedMesh) {
  WAVANIM_REQUIRE_DATA(data);
  const struct {
    const char* fbx;
    const char* obj;
    int frame;
  } cases[] = {{"maya_kenney_character_7700_binary.fbx", "maya_kenney_character_4.obj", 4},
               {"maya_kenney_character_7700_binary.fbx", "maya_kenney_character_9.obj", 9}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.obj);
    const ImportedClip clip = ImportClip(data + "/fbx/ufbx/" + c.fbx);
    const std::vector<SkinnedMesh> meshes = ReadAssimpSkinnedMeshes(clip);
    ASSERT_FALSE(meshes.empty());
    const std::vector<glm::dvec3> obj = ReadObjVertices(data + "/fbx/ufbx/" + c.obj);
    ASSERT_FALSE(obj.empty());
    const Skeleton& s = *clip.clip.skeleton;
    std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count())), model(local.size());
    const int frame = std::min(c.frame, clip.clip.frame_count - 1);
    ClipFrameLocalPose<double>(clip.clip, frame, local);
    LocalToModelTransforms<double>(s, local, model);
    std::vector<glm::dvec3> skinned;
    for (const SkinnedMesh& m : meshes)
      for (std::size_t v = 0; v < m.positions.size(); ++v) {
        glm::dvec3 p(0.0);
        for (int k = 0; k < 4; ++k) {
          const int j = m.joints[v][static_cast<std::size_t>(k)];
          const TransformT<double>& x = model[static_cast<std::size_t>(j)];
          const glm::dmat4 joint = glm::translate(glm::dmat4(1.0), x.translation) * glm::dmat4(glm::mat3_cast(x.rotation)) * glm::scale(glm::dmat4(1.0), x.scale);
          p += double(m.weights[v][k]) * glm::dvec3(joint * glm::dmat4(m.inverse_bind[static_cast<std::size_t>(j)]) * glm::dvec4(glm::dvec3(m.positions[v]), 1.0));
        }
        skinned.push_back(p * 100.0);  // metres to the OBJ's cm
      }
    auto farthest = [](const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
      double worst = 0.0;
      for (const glm::dvec3& a : from) {
        double nearest = 1e300;
        for (const glm::dvec3& b : to) nearest = std::min(nearest, glm::length(a - b));
        worst = std::max(worst, nearest);
      }
      return worst;
    };
    const double skinned_to_obj = farthest(skinned, obj), obj_to_skinned = farthest(obj, skinned);
    std::printf("%s frame %d: %zu skinned vertices, %zu OBJ vertices; farthest %.2e / %.2e cm\n", c.obj, frame, skinned.size(), obj.size(),
                skinned_to_obj, obj_to_skinned);
    EXPECT_LT(skinned_to_obj, 1e-3);
    EXPECT_LT(obj_to_skinned, 1e-3);
  }
}

// The tool's commands read FBX as any clip: bake, convert, retarget, and
// train-prior (the FBX clips retargeted onto the CMU subject's skeleton).
class DataFbxCli : public testing::ScratchDirTest {};

TEST_F(DataFbxCli, CommandsTakeFbxClips) {
  WAVANIM_REQUIRE_DATA(data);
  const std::string walk = data + "/fbx/ozz/walk.fbx";
  for (const std::string& command :
       {"bake " + walk + " -o " + Path("walk.wclip") + " --quiet", "convert " + walk + " -o " + Path("walk.glb"),
        "retarget " + walk + " --onto " + data + "/cmu-amc/01/01.asf -o " + Path("walk.bvh") + " --quiet",
        "train-prior " + data + "/fbx/ozz " + data + "/cmu-amc/01 -o " + Path("ozz.wprior") + " --components 1 --factors 2 --quiet"}) {
    const testing::ToolResult r = testing::RunTool(command);
    EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.out;
  }
  EXPECT_EQ(ImportClip(Path("walk.bvh")).clip.frame_count, ImportClip(walk).clip.frame_count);
}

}  // namespace
}  // namespace wavanim

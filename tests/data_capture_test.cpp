// capture/ on real data: the one real RGB-D frame of ../shared/data (PCL's
// five_people.pcd, binary_compressed) loads with its valid points and
// colours, normals estimated toward the sensor; a CMU clip is tracked
// through its synthetic capture within a bound (docs/capture.md).
#include <set>

#include <gtest/gtest.h>

#include "test_support.h"
#include "wavanim/bake/import/gltf_mesh.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/capture/articulated_icp.h"
#include "wavanim/capture/capture_metrics.h"
#include "wavanim/capture/cloud_files.h"
#include "wavanim/capture/cloud_synthesis.h"
#include "wavanim/capture/pcd_io.h"
#include "wavanim/bake/pose_clip_writer.h"
#include "wavanim/capture/skinned_surface.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim::capture {
namespace {

TEST(DataCapture, RealPcdFrameLoads) {
  WAVANIM_REQUIRE_DATA(data);
  const std::string path = data + "/pointcloud/pcl/five_people.pcd";
  const PcdCloud pcd = ReadPcdFile(path);
  EXPECT_EQ(pcd.width, 640u);
  EXPECT_EQ(pcd.height, 480u);
  EXPECT_EQ(pcd.cloud.size(), 239'075u);  // the README's valid points
  EXPECT_EQ(pcd.missing, 640u * 480u - 239'075u);
  ASSERT_TRUE(pcd.cloud.has_colors());
  EXPECT_EQ(pcd.cloud.Validate(), "");
  // Colours vary (not all one value) and depths are in front of the sensor.
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < pcd.cloud.size(); i += 97) colours.insert(pcd.cloud.colors[i][0] << 16 | pcd.cloud.colors[i][1] << 8 | pcd.cloud.colors[i][2]);
  EXPECT_GT(colours.size(), 100u);
  for (std::size_t i = 0; i < pcd.cloud.size(); i += 101) EXPECT_GT(pcd.cloud.positions[i].z, 0.0f);
  const PointCloud with_normals = ReadCloudFile(path);
  ASSERT_TRUE(with_normals.has_normals());
  int facing = 0, counted = 0;
  for (std::size_t i = 0; i < with_normals.size(); i += 101, ++counted) facing += glm::dot(with_normals.normals[i], -with_normals.positions[i]) >= 0.0f;
  EXPECT_EQ(facing, counted);  // toward the viewpoint (the origin)
}

TEST(DataCapture, HeldOutCmuClipTrackedWithinBound) {
  WAVANIM_REQUIRE_DATA(data);
  const ImportedClip source = ImportClip(data + "/cmu/daz/06/06_01.bvh");
  const Clip all = SubsampleClip(source.clip, 30.0);
  const Clip truth = ClipFrames(all, 5, 60);
  const Skeleton& s = *truth.skeleton;
  const ArticulatedBody body = ArticulatedBody::FromSkeleton(s);
  const std::vector<DepthCamera> cameras = RingOfCamerasAround(truth, body.height(), 10, 3.0);
  CloudSynthesisOptions o;
  o.noise_cm = 1.0;
  std::vector<glm::dmat4> model(static_cast<std::size_t>(s.joint_count()));
  std::vector<TransformT<double>> pose(model.size());
  ClipFrameLocalPose<double>(truth, 0, pose);
  ComputeModelMatrices(truth, 0, model);
  ArticulatedTracker tracker(s, body, pose, SynthesizeCloud(body, model, cameras, o, 0));
  Clip tracked;
  tracked.skeleton = truth.skeleton;
  tracked.sample_rate = 30.0;
  tracked.Allocate(60);
  PoseClipWriter writer(&tracked);
  writer.Store(0, pose);
  for (int f = 1; f < 60; ++f) {
    ComputeModelMatrices(truth, f, model);
    tracker.Track(SynthesizeCloud(body, model, cameras, o, static_cast<std::uint64_t>(f)));
    tracker.LocalPose(pose);
    writer.Store(f, pose);
  }
  EXPECT_LT(MeanJointError(truth, tracked), 0.03);  // measured 1.5 cm (docs/capture.md)
}

TEST(DataCapture, SkinnedGltfCharacterSurface) {
  WAVANIM_REQUIRE_DATA(data);
  const std::string path = data + "/gltf/CesiumMan/CesiumMan.glb";
  const ImportedClip character = ImportClip(path);
  const SkinnedSurface surface(ReadGltfSkinnedMeshes(character), path);
  std::vector<glm::dmat4> model(static_cast<std::size_t>(character.clip.skeleton->joint_count()));
  ComputeModelMatrices(character.clip, 0, model);
  const std::vector<SurfacePoint> points = surface.Sample(model, 5000, 1, 0);
  ASSERT_EQ(points.size(), 5000u);
  // Standing, Y up, about 1.4 m tall (the character as any glTF viewer shows it).
  glm::dvec3 low(1e30), high(-1e30);
  std::set<int> colours;
  for (const SurfacePoint& p : points) {
    low = glm::min(low, p.position), high = glm::max(high, p.position);
    colours.insert(p.colour[0] << 16 | p.colour[1] << 8 | p.colour[2]);
    EXPECT_NEAR(glm::length(p.normal), 1.0, 1e-6);
  }
  EXPECT_NEAR(high.y - low.y, 1.44, 0.1);
  EXPECT_GT(colours.size(), 200u);  // from the texture, not one base colour
  // Posed differently at another frame.
  ComputeModelMatrices(character.clip, 12, model);
  EXPECT_NE(surface.Sample(model, 10, 1, 0)[0].position, points[0].position);
}

}  // namespace
}  // namespace wavanim::capture

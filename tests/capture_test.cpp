// capture/: point-cloud files, the clustered k-d tree, synthetic captures,
// ARTICP tracking, the .wpcs stream and the capture metrics.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "test_support.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/import/gltf_mesh.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/capture/articulated_icp.h"
#include "wavanim/capture/capture_metrics.h"
#include "wavanim/capture/cloud_stream.h"
#include "wavanim/capture/cloud_synthesis.h"
#include "wavanim/capture/clustered_kd_tree.h"
#include "wavanim/capture/image_codec.h"
#include "wavanim/capture/normal_estimation.h"
#include "wavanim/capture/pcd_io.h"
#include "wavanim/capture/ply_io.h"
#include "wavanim/bake/pose_clip_writer.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim::capture {
namespace {

using testing::RunTool;
using testing::ScratchDirTest;
using testing::Slurp;

PointCloud SmallCloud() {
  PointCloud c;
  for (int i = 0; i < 50; ++i) {
    c.positions.emplace_back(0.01f * i, std::sin(0.3f * i), -0.5f + 0.02f * i);
    c.normals.emplace_back(0.0f, 1.0f, 0.0f);
    c.colors.push_back({static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(2 * i), static_cast<std::uint8_t>(255 - i)});
  }
  return c;
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// ---- PLY ----

TEST(Ply, BinaryRoundTripIsExact) {
  const PointCloud c = SmallCloud();
  const PointCloud back = ParsePly(PlyBytes(c), "c.ply");
  ASSERT_EQ(back.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(back.positions[i], c.positions[i]);
    EXPECT_EQ(back.normals[i], c.normals[i]);
    EXPECT_EQ(back.colors[i], c.colors[i]);
  }
}

TEST(Ply, AsciiWithOtherPropertiesAndFacesAndBigEndian) {
  const std::string ascii =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar alpha\nproperty float diffuse_red\nproperty float diffuse_green\nproperty float diffuse_blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n1 2 3 255 1 0 0.5\n-1 -2 -3 0 0 1 0\n3 0 1 1\n";
  const PointCloud a = ParsePly(ascii, "a.ply");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.positions[1], glm::vec3(-1, -2, -3));
  EXPECT_FALSE(a.has_normals());
  EXPECT_EQ(a.colors[0], (Rgb{255, 0, 128}));
  // A face element before the vertices, big-endian doubles.
  std::string big = "ply\nformat binary_big_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 1\n"
                    "property double x\nproperty double y\nproperty double z\nend_header\n";
  big += std::string("\x02\x00\x00\x00\x01\x00\x00\x00\x02", 9);
  for (const double v : {0.5, -1.25, 3.0}) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    for (int i = 7; i >= 0; --i) big.push_back(static_cast<char>(b[i]));
  }
  const PointCloud b = ParsePly(big, "b.ply");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b.positions[0], glm::vec3(0.5f, -1.25f, 3.0f));
}

TEST(Ply, BadInputNamesTheFileAndPlace) {
  const std::string good = PlyBytes(SmallCloud());
  // Fixed-size vertices: a short file is refused from the header's count.
  EXPECT_NE(ErrorOf([&] { ParsePly(good.substr(0, good.size() - 7), "t.ply"); }).find("t.ply:header: element 'vertex' claims 50"), std::string::npos);
  // Variable-size elements: the place where the bytes run out.
  const std::string list = "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 1\n"
                           "property float x\nproperty float y\nproperty float z\nend_header\n" + std::string("\xc8\0\0\0\0\0\0\0\0\0\0\0\0", 13);
  const std::string after_count = std::to_string(list.find("end_header\n") + 11 + 1);  // the list claims 200 ints
  EXPECT_NE(ErrorOf([&] { ParsePly(list, "f.ply"); }).find("f.ply:byte " + after_count + ": file ends inside a list"), std::string::npos);
  std::string lying = good;
  lying.replace(lying.find("vertex 50"), 9, "vertex 5000000");
  const std::string e = ErrorOf([&] { ParsePly(lying, "l.ply"); });
  EXPECT_NE(e.find("l.ply:header"), std::string::npos) << e;
  EXPECT_NE(e.find("claims 5000000"), std::string::npos) << e;
  const std::string nan = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 nan 2\n";
  EXPECT_NE(ErrorOf([&] { ParsePly(nan, "n.ply"); }).find("n.ply:8: vertex 0 has a non-finite position"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParsePly("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", "x.ply"); }).find("no x, y and z"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParsePly("solid cube\n", "s.ply"); }).find("not a PLY file"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParsePly("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n", "short.ply"); })
                .find("short.ply"),
            std::string::npos);
}

// ---- PCD ----

TEST(Pcd, AsciiSkipsMissingPointsAndReadsPackedColour) {
  float rgb;
  const std::uint32_t bits = 0x00ff8000;  // r 255, g 128, b 0
  std::memcpy(&rgb, &bits, 4);
  char colour[64];
  std::snprintf(colour, sizeof colour, "%.9g", static_cast<double>(rgb));
  const std::string pcd = std::string("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                                      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3 ") + colour + "\nnan nan nan " + colour + "\n4 5 6 " + colour + "\n";
  const PcdCloud c = ParsePcd(pcd, "a.pcd");
  ASSERT_EQ(c.cloud.size(), 2u);
  EXPECT_EQ(c.missing, 1u);
  EXPECT_EQ(c.cloud.positions[1], glm::vec3(4, 5, 6));
  EXPECT_EQ(c.cloud.colors[0], (Rgb{255, 128, 0}));
}

// LZF literal runs (a valid stream without back-references), for tests.
std::string LzfLiterals(const std::string& data) {
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, data.size() - i);
    out.push_back(static_cast<char>(n - 1));
    out += data.substr(i, n);
  }
  return out;
}

TEST(Pcd, BinaryAndCompressedAgree) {
  const std::string header = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  const float aos[6] = {1, 2, 3, 4, 5, 6};
  const std::string binary = header + "DATA binary\n" + std::string(reinterpret_cast<const char*>(aos), 24);
  const float soa[6] = {1, 4, 2, 5, 3, 6};
  const std::string raw(reinterpret_cast<const char*>(soa), 24), lzf = LzfLiterals(raw);
  std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), 24};
  const std::string compressed = header + "DATA binary_compressed\n" + std::string(reinterpret_cast<const char*>(sizes), 8) + lzf;
  const PcdCloud a = ParsePcd(binary, "b.pcd"), b = ParsePcd(compressed, "c.pcd");
  ASSERT_EQ(a.cloud.size(), 2u);
  ASSERT_EQ(b.cloud.size(), 2u);
  EXPECT_EQ(a.cloud.positions, b.cloud.positions);
  EXPECT_EQ(b.cloud.positions[1], glm::vec3(4, 5, 6));
  // Lying sizes and references are errors, not reads out of bounds.
  std::string lying = compressed;
  std::uint32_t big = 1u << 30;
  std::memcpy(lying.data() + header.size() + 23 + 4, &big, 4);
  EXPECT_NE(ErrorOf([&] { ParsePcd(lying, "l.pcd"); }).find("l.pcd"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParsePcd(binary.substr(0, binary.size() - 3), "t.pcd"); }).find("t.pcd"), std::string::npos);
  std::string reference = header + "DATA binary_compressed\n";
  const std::uint32_t bad[2] = {2, 24};
  reference += std::string(reinterpret_cast<const char*>(bad), 8) + std::string("\x20\x05", 2);  // a reference before the start
  EXPECT_NE(ErrorOf([&] { ParsePcd(reference, "r.pcd"); }).find("back-reference before the start"), std::string::npos);
}

// ---- normals, k-d trees ----

TEST(Normals, PlaneNormalsFaceTheViewpoint) {
  PointCloud c;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) c.positions.emplace_back(0.01f * i, 0.0f, 0.01f * j);
  NormalEstimationOptions o;
  o.viewpoint = glm::vec3(0.1f, -2.0f, 0.1f);
  EstimateNormals(&c, o);
  for (const glm::vec3& n : c.normals) EXPECT_NEAR(n.y, -1.0f, 1e-4f);
}

TEST(ClusteredKdTree, NearestIsTheNearestCompatiblePoint) {
  PointCloud c;
  for (int i = 0; i < 400; ++i) {
    c.positions.emplace_back(std::sin(1.3f * i), std::cos(0.7f * i), 0.001f * i);
    c.normals.push_back(i % 2 ? glm::vec3(0, 1, 0) : glm::vec3(0, -1, 0));
    c.colors.push_back(i % 3 ? Rgb{200, 20, 20} : Rgb{20, 20, 200});
  }
  ClusteredKdTree tree;
  tree.Build(c, ClusteringOptions{});
  for (int q = 0; q < 50; ++q) {
    const glm::vec3 p(std::cos(2.1f * q), std::sin(0.9f * q), 0.2f);
    const glm::vec3 n(0, 1, 0);
    const Rgb red{210, 25, 25};
    std::uint32_t k;
    float d2;
    ASSERT_TRUE(tree.Nearest(p, tree.ClusterOf(n, red), 100.0f, &k, &d2));
    // Brute force among points of the same normal and colour.
    float best = 1e30f;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c.normals[i].y > 0 && c.colors[i][0] > 100) best = std::min(best, glm::dot(c.positions[i] - p, c.positions[i] - p));
    EXPECT_FLOAT_EQ(d2, best);
    EXPECT_GT(c.normals[k].y, 0.0f);
  }
}

// ---- bodies, synthetic captures, tracking ----

struct Capture {
  ImportedClip walk;
  Clip clip;
  ArticulatedBody body;
  std::vector<DepthCamera> cameras;
};

Capture MakeCapture(int frames, double fps) {
  SyntheticWalkOptions o;
  o.frames = static_cast<int>(frames * 120 / fps) + 1;
  ImportedClip walk = MakeSyntheticWalk(o);
  Clip clip = SubsampleClip(walk.clip, fps);
  ArticulatedBody body = ArticulatedBody::FromSkeleton(*clip.skeleton);
  std::vector<DepthCamera> cameras = RingOfCamerasAround(clip, body.height(), 8, 3.0);
  return {std::move(walk), std::move(clip), std::move(body), std::move(cameras)};
}

std::vector<PointCloud> Clouds(const Capture& c, const CloudSynthesisOptions& o) {
  std::vector<PointCloud> out;
  std::vector<glm::dmat4> model(static_cast<std::size_t>(c.clip.skeleton->joint_count()));
  for (int f = 0; f < c.clip.frame_count; ++f) {
    ComputeModelMatrices(c.clip, f, model);
    out.push_back(SynthesizeCloud(c.body, model, c.cameras, o, static_cast<std::uint64_t>(f)));
  }
  return out;
}

TEST(ArticulatedBody, CmuSkeletonLinksAndSegmentation) {
  const Capture c = MakeCapture(2, 30);
  const Skeleton& s = *c.clip.skeleton;
  // Every link is carried by a rotating joint (or the root), parents first.
  for (std::size_t l = 0; l < c.body.links().size(); ++l) {
    const BodyLink& link = c.body.links()[l];
    EXPECT_TRUE(s.HasEulerRotation(link.joint) || s.joints[link.joint].parent < 0) << link.name;
    EXPECT_LT(link.parent, static_cast<int>(l));
    EXPECT_FALSE(link.capsules.empty());
  }
  EXPECT_GE(c.body.links().size(), 14u);  // torso, head, arms, legs
  // Surface points of a link's capsules segment to that link.
  std::vector<glm::dmat4> model(static_cast<std::size_t>(s.joint_count()));
  ComputeModelMatrices(c.clip, 0, model);
  CloudSynthesisOptions o;
  o.points = 3000;
  o.drop = 0.0;
  const PointCloud cloud = SynthesizeCloud(c.body, model, c.cameras, o, 0);
  std::vector<float> distance;
  c.body.Segment(cloud.positions, model, &distance);
  for (const float d : distance) EXPECT_LT(d, 2e-3f);  // noise 0: on the surface
}

TEST(CloudSynthesis, CountsNoiseAndDeterminism) {
  const Capture c = MakeCapture(2, 30);
  std::vector<glm::dmat4> model(static_cast<std::size_t>(c.clip.skeleton->joint_count()));
  ComputeModelMatrices(c.clip, 1, model);
  CloudSynthesisOptions o;
  o.points = 4000;
  o.drop = 0.75;
  o.noise_cm = 1.0;
  const PointCloud a = SynthesizeCloud(c.body, model, c.cameras, o, 1), b = SynthesizeCloud(c.body, model, c.cameras, o, 1);
  EXPECT_EQ(a.size(), 1000u);
  EXPECT_EQ(PlyBytes(a), PlyBytes(b));
  EXPECT_NE(PlyBytes(a), PlyBytes(SynthesizeCloud(c.body, model, c.cameras, o, 2)));
  std::vector<float> distance;
  c.body.Segment(a.positions, model, &distance);
  double sum2 = 0;
  for (const float d : distance) sum2 += static_cast<double>(d) * d;
  const double rms = std::sqrt(sum2 / static_cast<double>(distance.size()));
  EXPECT_GT(rms, 0.004);  // the 1 cm depth noise, seen from the surface at random angles
  EXPECT_LT(rms, 0.012);
}

Clip Track(const Capture& c, const std::vector<PointCloud>& clouds, const TrackerOptions& options) {
  std::vector<TransformT<double>> pose(static_cast<std::size_t>(c.clip.skeleton->joint_count()));
  ClipFrameLocalPose<double>(c.clip, 0, pose);
  return TrackSequence(c.clip.skeleton, c.body, pose, clouds, c.clip.sample_rate, options).motion;
}

TEST(ArticulatedIcp, TracksASyntheticWalkBetterThanRigidIcp) {
  const Capture c = MakeCapture(12, 30);
  CloudSynthesisOptions o;
  o.points = 4000;
  o.noise_cm = 0.5;
  const std::vector<PointCloud> clouds = Clouds(c, o);
  const Clip articulated = Track(c, clouds, TrackerOptions{});
  TrackerOptions rigid;
  rigid.method = TrackingMethod::kRigid;
  const double e = MeanJointError(c.clip, articulated), r = MeanJointError(c.clip, Track(c, clouds, rigid));
  EXPECT_LT(e, 0.03) << "articulated " << e << " m";
  EXPECT_LT(e, 0.5 * r) << "articulated " << e << " m, rigid " << r << " m";
  // Deterministic: the same clouds give the same motion.
  EXPECT_EQ(Track(c, clouds, TrackerOptions{}).samples, articulated.samples);
}

TEST(ArticulatedIcp, FirstPoseFitFindsAShiftedTurnedBody) {
  const Capture c = MakeCapture(2, 30);
  const Skeleton& s = *c.clip.skeleton;
  std::vector<TransformT<double>> rest(static_cast<std::size_t>(s.joint_count()));
  RestLocalPose<double>(s, rest);
  rest[0].translation += glm::dvec3(0.3, 0.0, -0.2);
  rest[0].rotation = glm::angleAxis(0.35, glm::dvec3(0, 1, 0)) * rest[0].rotation;
  std::vector<glm::dmat4> model(rest.size());
  for (int j = 0; j < s.joint_count(); ++j) model[j] = (s.joints[j].parent < 0 ? glm::dmat4(1.0) : model[s.joints[j].parent]) * ToMatrix(rest[j]);
  CloudSynthesisOptions o;
  o.points = 5000;
  o.drop = 0.5;
  const PointCloud cloud = SynthesizeCloud(c.body, model, c.cameras, o, 0);
  const std::vector<TransformT<double>> fitted = FitFirstPose(s, c.body, cloud);
  // Joints where the body is, not where the rest pose was.
  std::vector<glm::dmat4> fit(rest.size());
  double error = 0.0, unfitted = 0.0;
  std::vector<TransformT<double>> start(rest.size());
  RestLocalPose<double>(s, start);
  std::vector<glm::dmat4> at_rest(rest.size());
  for (int j = 0; j < s.joint_count(); ++j) {
    fit[j] = (s.joints[j].parent < 0 ? glm::dmat4(1.0) : fit[s.joints[j].parent]) * ToMatrix(fitted[j]);
    at_rest[j] = (s.joints[j].parent < 0 ? glm::dmat4(1.0) : at_rest[s.joints[j].parent]) * ToMatrix(start[j]);
    error += glm::distance(glm::dvec3(fit[j][3]), glm::dvec3(model[j][3])) / s.joint_count();
    unfitted += glm::distance(glm::dvec3(at_rest[j][3]), glm::dvec3(model[j][3])) / s.joint_count();
  }
  EXPECT_LT(error, 0.07) << "mean joint error " << error << " m (" << unfitted << " m at rest)";  // measured 5.3 cm
  EXPECT_LT(error, 0.2 * unfitted) << "mean joint error " << error << " m (" << unfitted << " m at rest)";
}

TEST(SkinnedSurface, AClipWithoutAMeshIsRefused) {
  const Capture c = MakeCapture(2, 30);
  ImportedClip walk = c.walk;
  EXPECT_NE(ErrorOf([&] { ReadGltfSkinnedMeshes(walk); }).find("not a glTF clip"), std::string::npos);
}

// ---- images and the stream ----

TEST(ImageCodec, PngIsLosslessAndJpegSharesTables) {
  GreyImage g{7, 5, {}};
  for (int i = 0; i < 35; ++i) g.pixels.push_back(static_cast<std::uint16_t>(i * 1871 % 65536));
  GreyImage back;
  ASSERT_EQ(DecodePng(EncodePng(g, 16), 1000, &back), "");
  EXPECT_EQ(back.pixels, g.pixels);
  for (auto& p : g.pixels) p &= 0xff;
  ASSERT_EQ(DecodePng(EncodePng(g, 8), 1000, &back), "");
  EXPECT_EQ(back.pixels, g.pixels);
  EXPECT_NE(DecodePng(EncodePng(g, 8), 10, &back), "");  // more pixels than allowed
  RgbImage rgb{16, 8, std::vector<std::uint8_t>(16 * 8 * 3, 90)};
  JpegEncoder encoder(90);
  const std::string image = encoder.Encode(rgb);
  JpegDecoder decoder;
  ASSERT_EQ(decoder.LoadTables(encoder.tables()), "");
  RgbImage out;
  ASSERT_EQ(decoder.Decode(image, 16, 8, &out), "");
  for (const std::uint8_t v : out.pixels) EXPECT_NEAR(v, 90, 2);
  EXPECT_NE(decoder.Decode(image.substr(0, image.size() / 2), 16, 8, &out), "");
  EXPECT_NE(decoder.Decode(image, 8, 8, &out), "");
}

TEST(CloudStream, RoundTripResidualsHelpAndBadBytesAreRefused) {
  const Capture c = MakeCapture(10, 30);
  CloudSynthesisOptions o;
  o.points = 6000;
  const std::vector<PointCloud> clouds = Clouds(c, o);
  std::vector<glm::dmat4> model(static_cast<std::size_t>(c.clip.skeleton->joint_count()));
  ComputeModelMatrices(c.clip, 0, model);
  const std::vector<PointCloud> links = c.body.LinkModels(clouds[0], model, 0.1);
  CloudStreamOptions full, none;
  none.residual_percent = 0;
  CloudStreamReport report;
  const std::string bytes = EncodeCloudStream(c.body, links, c.clip, clouds, full, &report);
  EXPECT_EQ(bytes, EncodeCloudStream(c.body, links, c.clip, clouds, full));  // deterministic
  EXPECT_GT(report.ratio(), 5.0);
  const std::string motion_only = EncodeCloudStream(c.body, links, c.clip, clouds, none);
  EXPECT_LT(motion_only.size(), bytes.size() / 2);
  const CloudStreamReader reader(bytes, "s.wpcs"), coarse(motion_only, "m.wpcs");
  ASSERT_EQ(reader.frame_count(), c.clip.frame_count);
  EXPECT_LT(MeanJointError(c.clip, reader.motion()), 0.002);  // the baked motion
  double with = 0, without = 0;
  for (int f = 0; f < reader.frame_count(); ++f) {
    with += MeasureGeometryPsnr(clouds[static_cast<std::size_t>(f)], reader.DecodeFrame(f)).d2_db;
    without += MeasureGeometryPsnr(clouds[static_cast<std::size_t>(f)], coarse.DecodeFrame(f)).d2_db;
  }
  EXPECT_GT(with, without);
  EXPECT_GT(with / reader.frame_count(), 40.0);
  // Corruption anywhere fails the CRC; a short file is refused.
  std::string bad = bytes;
  bad[bad.size() / 2] ^= 0x40;
  EXPECT_NE(ErrorOf([&] { CloudStreamReader r(bad, "bad.wpcs"); }).find("bad.wpcs: CRC mismatch"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { CloudStreamReader r(bytes.substr(0, 100), "short.wpcs"); }).find("short.wpcs"), std::string::npos);
  // A cylinder whose axis is not perpendicular to its reference (CRC fixed
  // up): refused before any point could be thrown to infinity.
  std::string skewed = bytes;
  const float tilted = 0.7f;
  std::memcpy(skewed.data() + 36 + 4 + 12, &tilted, 4);  // link 0: joint, origin[3], axis.x
  const std::uint32_t crc = Crc32(skewed.data(), skewed.size() - 4);
  std::memcpy(skewed.data() + skewed.size() - 4, &crc, 4);
  EXPECT_NE(ErrorOf([&] { CloudStreamReader r(skewed, "skew.wpcs"); }).find("skew.wpcs:byte 36: a link cylinder is degenerate"), std::string::npos)
      << ErrorOf([&] { CloudStreamReader r(skewed, "skew.wpcs"); });
  EXPECT_NE(ErrorOf([&] { CloudStreamReader r("WPC", "tiny.wpcs"); }).find("tiny.wpcs"), std::string::npos);
}

TEST(CaptureMetrics, PsnrAndBall) {
  PointCloud a;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      a.positions.emplace_back(0.05f * i, 0.05f * j, 0.0f);
      a.normals.emplace_back(0, 0, 1);
    }
  PointCloud b = a;
  for (glm::vec3& p : b.positions) p.z += 0.001f;  // 1 mm along the normals
  const GeometryPsnr p = MeasureGeometryPsnr(a, b);
  EXPECT_NEAR(p.d1_mse, 1e-6, 1e-8);
  EXPECT_NEAR(p.d2_mse, 1e-6, 1e-8);
  EXPECT_NEAR(p.peak, std::sqrt(2.0) * 1.45, 1e-4);
  EXPECT_NEAR(p.d1_db, 10 * std::log10(p.peak * p.peak / 1e-6), 0.01);
  EXPECT_GT(RenderedViewPsnr(a, a), 900.0);
  PointCloud sphere;
  for (int i = 0; i < 2000; ++i) {
    const double z = -1 + 2.0 * (i + 0.5) / 2000, t = 2.399963 * i, r = std::sqrt(1 - z * z);
    sphere.positions.emplace_back(0.7 * r * std::cos(t), 0.7 * z, 0.7 * r * std::sin(t));
  }
  EXPECT_NEAR(BoundingBall(sphere.positions).radius, 0.7, 0.02);
}

// ---- the commands ----

class CaptureCli : public ScratchDirTest {};

TEST_F(CaptureCli, SynthTrackCompressDecompress) {
  SyntheticWalkOptions o;
  o.frames = 49;
  ExportBvhFile(MakeSyntheticWalk(o), Path("walk.bvh"));
  const auto synth = RunTool("synth-cloud " + Path("walk.bvh") + " -o " + Path("frames") + " --points 4000 --noise 0.5 --fps 30");
  ASSERT_EQ(synth.exit_code, 0) << synth.out;
  EXPECT_TRUE(std::filesystem::exists(Path("frames/frame_00012.ply")));
  EXPECT_TRUE(std::filesystem::exists(Path("frames/truth.bvh")));
  EXPECT_NE(Slurp(Path("frames/cameras.json")).find("\"rate\": 30"), std::string::npos);
  const auto track = RunTool("track-cloud " + Path("frames") + " --skeleton " + Path("frames/truth.bvh") + " --first-pose " + Path("frames/truth.bvh") +
                             " -o " + Path("motion.bvh"));
  ASSERT_EQ(track.exit_code, 0) << track.out;
  EXPECT_NE(track.out.find("frame_00012.ply: 1000 points"), std::string::npos) << track.out;
  const auto compress = RunTool("compress-cloud " + Path("frames") + " --motion " + Path("motion.bvh") + " -o " + Path("s.wpcs"));
  ASSERT_EQ(compress.exit_code, 0) << compress.out;
  const auto inspect = RunTool("inspect " + Path("s.wpcs"));
  ASSERT_EQ(inspect.exit_code, 0) << inspect.out;
  EXPECT_NE(inspect.out.find("\"frames\": 13"), std::string::npos) << inspect.out;
  EXPECT_NE(RunTool("inspect " + Path("frames/frame_00000.ply")).out.find("\"points\": 1000"), std::string::npos);
  const auto decompress = RunTool("decompress-cloud " + Path("s.wpcs") + " -o " + Path("out"));
  ASSERT_EQ(decompress.exit_code, 0) << decompress.out;
  EXPECT_GT(ReadPlyFile(Path("out/frame_00012.ply")).size(), 500u);
  // A bad frame: a clear error naming it, nothing written.
  std::string bytes = Slurp(Path("frames/frame_00003.ply"));
  bytes.resize(bytes.size() - 10);
  std::ofstream(Path("frames/frame_00003.ply"), std::ios::binary) << bytes;
  const auto bad = RunTool("track-cloud " + Path("frames") + " --skeleton " + Path("frames/truth.bvh") + " -o " + Path("bad.bvh"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("frame_00003.ply:header: element 'vertex' claims"), std::string::npos) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(Path("bad.bvh")));
}

}  // namespace
}  // namespace wavanim::capture

// BVH reader and writer on synthetic and hand-written files.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// CRLF line ends, tabs, a root listing rotations before positions, a non-root
// joint with 6 channels, a joint with two rotation channels in XZ order, an
// End Site, and a Frame Time in exponent form. Units: centimetres (1.6 m tall).
const char* kHandWritten =
    "HIERARCHY\r\n"
    "ROOT\tpelvis\r\n"
    "{\r\n"
    "\tOFFSET 0 0 0\r\n"
    "\tCHANNELS 6 Zrotation Xrotation Yrotation Xposition Yposition Zposition\r\n"
    "\tJOINT spine\r\n"
    "\t{\r\n"
    "\t\tOFFSET 0 80 0\r\n"
    "\t\tCHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation\r\n"
    "\t\tJOINT neck\r\n"
    "\t\t{\r\n"
    "\t\t\tOFFSET 0 80 0\r\n"
    "\t\t\tCHANNELS 2 Xrotation Zrotation\r\n"
    "\t\t\tEnd Site\r\n"
    "\t\t\t{\r\n"
    "\t\t\t\tOFFSET 0 10 0\r\n"
    "\t\t\t}\r\n"
    "\t\t}\r\n"
    "\t}\r\n"
    "}\r\n"
    "MOTION\r\n"
    "Frames:\t2\r\n"
    "Frame Time: 1e-2\r\n"
    "90 0 0 1 2 3   0 80 0 0 0 0   0 0\r\n"
    "0 0 0 0 0 0   5 70 0 0 90 0   10 20\r\n";

TEST(Bvh, ReadsTabsCrlfAnyChannelOrderAndSixChannelJoints) {
  const ImportedClip c = ImportBvh(kHandWritten, "hand.bvh");
  const Skeleton& s = *c.clip.skeleton;
  ASSERT_EQ(s.joint_count(), 3);
  EXPECT_EQ(s.channel_count(), 14);
  EXPECT_EQ(c.clip.frame_count, 2);
  EXPECT_NEAR(c.clip.sample_rate, 100.0, 1e-9);
  EXPECT_EQ(s.joints[0].rotation_order, RotationOrder::ZXY);
  EXPECT_EQ(s.joints[1].rotation_order, RotationOrder::XZY);
  EXPECT_EQ(s.joints[2].rotation_order, RotationOrder::XZY);
  ASSERT_EQ(s.end_sites.size(), 1u);
  EXPECT_EQ(c.source.unit_name, "cm");
  EXPECT_NEAR(s.joints[1].rest.translation.y, 0.8f, 1e-7);

  // Frame 0: root at (1, 2, 3) cm rotated 90 deg about z; spine at its offset.
  auto m = testing::ModelMatrices(c.clip, 0);
  EXPECT_NEAR(m[0][3].x, 0.01, 1e-7);
  EXPECT_NEAR(m[1][3].x, 0.01 - 0.8, 1e-6);  // z rotation takes +y to -x
  EXPECT_NEAR(m[1][3].y, 0.02, 1e-6);
  // Frame 1: the spine's position channels replace its OFFSET: (5, 70, 0) cm.
  m = testing::ModelMatrices(c.clip, 1);
  EXPECT_NEAR(m[1][3].x, 0.05, 1e-7);
  EXPECT_NEAR(m[1][3].y, 0.70, 1e-7);
  // Spine rotated 90 deg about z: the neck, 0.8 m up in the spine frame, goes to -x.
  EXPECT_NEAR(m[2][3].x, 0.05 - 0.8, 1e-6);
  EXPECT_NEAR(m[2][3].y, 0.70, 1e-6);
  // The neck's rotation is Rx(10) Rz(20) (listing order).
  std::vector<TransformT<double>> local(3);
  ClipFrameLocalPose<double>(c.clip, 1, std::span(local));
  const glm::dquat expected = AxisRotation<double>(0, 10 * kDeg) * AxisRotation<double>(2, 20 * kDeg);
  EXPECT_NEAR(std::abs(glm::dot(local[2].rotation, expected)), 1.0, 1e-7);
}

TEST(Bvh, SyntheticWalkRoundTripsExactly) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 300, .turn_degrees_per_second = 90});
  const std::string text = ExportBvh(walk);
  ImportOptions options;
  options.unit_in_metres = 0.01;
  const ImportedClip back = ImportBvh(text, "walk.bvh", options);
  ASSERT_EQ(back.clip.skeleton->LayoutHash(), walk.clip.skeleton->LayoutHash());
  EXPECT_EQ(back.clip.samples, walk.clip.samples);  // bit-exact: the writer prints round-trip digits
  const ErrorReport r = MeasureError(walk.clip, back.clip);
  EXPECT_EQ(r.max_joint_error_cm, 0.0);
  // And the text of a re-export is identical.
  EXPECT_EQ(ExportBvh(back), text);
}

TEST(Bvh, HandWrittenFileReExportsTheSameNumbers) {
  const ImportedClip c = ImportBvh(kHandWritten, "hand.bvh");
  const std::string out = ExportBvh(c);
  EXPECT_NE(out.find("CHANNELS 6 Zrotation Xrotation Yrotation Xposition Yposition Zposition"), std::string::npos);
  EXPECT_NE(out.find("CHANNELS 2 Xrotation Zrotation"), std::string::npos);
  EXPECT_NE(out.find("90 0 0 1 2 3 0 80 0 0 0 0 0 0\n"), std::string::npos) << out;
  EXPECT_NE(out.find("OFFSET 0 80 0"), std::string::npos);
}

TEST(Bvh, UnitIsGuessedFromHeightOrGiven) {
  ImportedClip c = ImportBvh(kHandWritten, "hand.bvh");
  EXPECT_NE(c.source.unit_reason.find("guessed"), std::string::npos);
  ImportOptions options;
  options.unit_in_metres = 0.001;
  options.unit_name = "mm";
  c = ImportBvh(kHandWritten, "hand.bvh", options);
  EXPECT_EQ(c.source.unit_name, "mm");
  EXPECT_NEAR(c.clip.skeleton->joints[1].rest.translation.y, 0.08f, 1e-8);
}

void ExpectImportError(const std::string& text, const std::string& expected_fragment) {
  testing::ExpectImportError([&] { ImportBvh(text, "bad.bvh"); }, expected_fragment);
  testing::ExpectImportError([&] { ImportBvh(text, "bad.bvh"); }, "bad.bvh:");
}


TEST(Bvh, BadInputsGiveErrorsWithFileAndLine) {
  const std::string good = kHandWritten;
  ExpectImportError(testing::ReplaceOnce(good, "Frames:\t2", "Frames:\t3"), "file ends in frame 2");
  ExpectImportError(testing::ReplaceOnce(good, "10 20\r\n", "10 20 30\r\n"), "more values than Frames x channels");
  ExpectImportError(testing::ReplaceOnce(good, "5 70 0", "5 nan 0"), "expected a finite number, found 'nan'");
  ExpectImportError(testing::ReplaceOnce(good, "5 70 0", "5 inf 0"), "found 'inf'");
  ExpectImportError(testing::ReplaceOnce(good, "5 70 0", "5 7x0 0"), "found '7x0'");
  ExpectImportError(testing::ReplaceOnce(good, "JOINT neck", "JOINT spine"), "duplicate joint name 'spine'");
  ExpectImportError(testing::ReplaceOnce(good, "CHANNELS 2 Xrotation Zrotation", "CHANNELS 3 Xrotation Zrotation"), "channel names");
  ExpectImportError(testing::ReplaceOnce(good, "CHANNELS 2 Xrotation Zrotation", "CHANNELS 2 Xrotation Xrotation"), "twice");
  ExpectImportError(testing::ReplaceOnce(good, "CHANNELS 2", "CHANNELS 9"), "0 to 6 channels");
  ExpectImportError(testing::ReplaceOnce(good, "Frame Time: 1e-2", "Frame Time: 0"), "Frame Time must be positive");
  ExpectImportError(testing::ReplaceOnce(good, "Frames:\t2", "Frames:\t0"), "no frames");
  ExpectImportError(testing::ReplaceOnce(good, "Frames:\t2", "Frames:\t99999999999"), "over the cap of 1000000 (--max-frames)");
  ExpectImportError(testing::ReplaceOnce(good, "Frames:\t2", "Frames:\t999999"), "more than the file can hold");
  ExpectImportError(testing::ReplaceOnce(good, "\t\t\tOFFSET 0 80 0\r\n", ""), "has no OFFSET");
  ExpectImportError(testing::ReplaceOnce(good, "OFFSET 0 10 0", "OFFSET 0 1e999 0"), "finite number");
  ExpectImportError(testing::ReplaceOnce(good, "5 70 0", "5 1e300 0"), "out of range");
  ExpectImportError(testing::ReplaceOnce(good, "OFFSET 0 10 0", "OFFSET 0 1e300 0"), "non-finite");
  ExpectImportError("", "expected 'HIERARCHY'");
  ExpectImportError("HIERARCHY\nMOTION\n", "expected 'ROOT'");
  // Line numbers point at the offending line.
  ExpectImportError(testing::ReplaceOnce(good, "5 70 0", "5 bad 0"), "bad.bvh:25:");
}

TEST(Bvh, TruncatedFilesNeverCrashAndFailBeforeTheLastLine) {
  const std::string good = kHandWritten;
  const std::size_t last_line = good.rfind("0 0 0 0 0 0");
  for (std::size_t cut = 0; cut < good.size(); ++cut) {
    const std::string prefix = good.substr(0, cut);
    if (cut < last_line) {
      EXPECT_THROW(ImportBvh(prefix, "cut.bvh"), ImportError) << "cut at " << cut;
    } else {
      try {
        ImportBvh(prefix, "cut.bvh");
      } catch (const ImportError&) {
      }
    }
  }
}

TEST(Bvh, DeeplyNestedHierarchyIsRejected) {
  std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 300; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
  EXPECT_THROW(ImportBvh(text, "deep.bvh"), ImportError);
}

}  // namespace
}  // namespace wavanim

namespace wavanim {
namespace {

TEST(Bvh, NamesAreWrittenSoThatTheyReadBackAsTheSameJoints) {
  ImportedClip walk = MakeSyntheticWalk({.frames = 3});
  auto renamed = std::make_shared<Skeleton>(*walk.clip.skeleton);
  Skeleton& s = *renamed;
  s.joints[1].name = "line\nbreak";
  s.joints[2].name = " padded ";
  s.joints[3].name = "brace{";
  s.joints[4].name = "line_break";  // what joints[1] becomes: made unique
  ASSERT_EQ(s.Finalize(), "");
  walk.clip.skeleton = renamed;
  const ImportedClip back = ImportBvh(ExportBvh(walk), "back.bvh");
  ASSERT_EQ(back.clip.skeleton->joint_count(), s.joint_count());
  EXPECT_EQ(back.clip.skeleton->joints[1].name, "line_break");
  EXPECT_EQ(back.clip.skeleton->joints[2].name, "_padded_");
  EXPECT_EQ(back.clip.skeleton->joints[3].name, "brace{_");
  EXPECT_EQ(back.clip.skeleton->joints[4].name, "line_break_4");
  for (int j = 5; j < s.joint_count(); ++j) EXPECT_EQ(back.clip.skeleton->joints[j].name, s.joints[j].name);
}

}  // namespace
}  // namespace wavanim

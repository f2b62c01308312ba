// ASF/AMC reader on a hand-written skeleton whose poses are computed by hand.
#include <gtest/gtest.h>

#include <numbers>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/import/asf_amc.h"

namespace wavanim {
namespace {

const char* kAsf =
    "# comment\n"
    ":version 1.10\n"
    ":name test\n"
    ":units\n"
    "  mass 1.0\n"
    "  length 0.45\n"
    "  angle deg\n"
    ":documentation\n"
    "   free text : with a colon\n"
    ":root\n"
    "   order TX TY TZ RX RY RZ\n"
    "   axis XYZ\n"
    "   position 0 0 0\n"
    "   orientation 0 0 0\n"
    ":bonedata\n"
    "  begin\n"
    "     id 1\n"
    "     name upper\n"
    "     direction 0 1 0\n"
    "     length 10\n"
    "     axis 0 0 90 XYZ\n"
    "     dof rx ry rz\n"
    "     limits (-90.0 90.0)\n"
    "            (-inf inf)\n"
    "            ( -45 45 )\n"
    "  end\n"
    "  begin\n"
    "     id 2\n"
    "     name lower\n"
    "     direction 2 0 0\n"
    "     length 5\n"
    "     axis 0 0 0 XYZ\n"
    "     dof rz\n"
    "  end\n"
    ":hierarchy\n"
    "  begin\n"
    "    root upper\n"
    "    upper lower\n"
    "  end\n";

const char* kAmc =
    ":FULLY-SPECIFIED\r\n"
    ":DEGREES\r\n"
    "1\r\n"
    "root 1 2 3 0 0 0\r\n"
    "upper 90 0 0\r\n"
    "lower 0\r\n"
    "2\r\n"
    "root 0 0 0 0 0 90\r\n"
    "upper 0 0 0\r\n"
    "lower 90\r\n"
    "3\r\n"
    "root 0 0 0 0 0 90\r\n";

constexpr double kUnit = 0.0254 / 0.45;

glm::dvec3 EndSitePosition(const Clip& clip, int frame) {
  const auto m = testing::ModelMatrices(clip, frame);
  const EndSite& e = clip.skeleton->end_sites.at(0);
  return glm::dvec3(m[e.parent] * glm::dvec4(glm::dvec3(e.offset), 1.0));
}

void ExpectNear(const glm::dvec3& a, const glm::dvec3& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(AsfAmc, AxisAndDofSemanticsMatchHandComputation) {
  const ImportedClip c = ImportAsfAmc(kAsf, "t.asf", kAmc, "t.amc");
  const Skeleton& s = *c.clip.skeleton;
  ASSERT_EQ(s.joint_count(), 3);
  EXPECT_EQ(c.clip.frame_count, 3);
  EXPECT_NEAR(c.source.unit_in_metres, kUnit, 1e-15);
  const int lower = s.FindJoint("lower");

  // Frame 0: upper has rx = 90 in an axis frame C = Rz(90): L = C Rx(90) C^-1 = Ry(90).
  auto m = testing::ModelMatrices(c.clip, 0);
  ExpectNear(glm::dvec3(m[lower][3]), glm::dvec3(1, 12, 3) * kUnit, 1e-6);
  ExpectNear(EndSitePosition(c.clip, 0), glm::dvec3(1, 12, -2) * kUnit, 1e-6);
  // Frame 1: root rz = 90, lower rz = 90.
  m = testing::ModelMatrices(c.clip, 1);
  ExpectNear(glm::dvec3(m[lower][3]), glm::dvec3(-10, 0, 0) * kUnit, 1e-6);
  ExpectNear(EndSitePosition(c.clip, 1), glm::dvec3(-15, 0, 0) * kUnit, 1e-6);
  // Frame 2 omits upper and lower: they hold their frame-1 values.
  ExpectNear(EndSitePosition(c.clip, 2), glm::dvec3(-15, 0, 0) * kUnit, 1e-6);
}

TEST(AsfAmc, LimitsUnitsAndRadians) {
  const ImportedClip c = ImportAsfAmc(kAsf, "t.asf", kAmc, "t.amc");
  const Skeleton& s = *c.clip.skeleton;
  const auto& idx = s.joint_channels(s.FindJoint("upper"));
  const Channel& rx = s.channels[idx[static_cast<int>(ChannelType::kEulerX)]];
  const Channel& ry = s.channels[idx[static_cast<int>(ChannelType::kEulerY)]];
  const Channel& rz = s.channels[idx[static_cast<int>(ChannelType::kEulerZ)]];
  EXPECT_TRUE(rx.has_limits);
  EXPECT_NEAR(rx.lower, -std::numbers::pi / 2, 1e-6);
  EXPECT_FALSE(ry.has_limits);  // (-inf inf)
  EXPECT_NEAR(rz.upper, std::numbers::pi / 4, 1e-6);
  // Root translation in metres.
  EXPECT_NEAR(c.clip.channel(0)[0], 1 * kUnit, 1e-7);
  // angle rad in the ASF: values are radians.
  std::string asf = kAsf;
  asf.replace(asf.find("angle deg"), 9, "angle rad");
  std::string amc = kAmc;
  amc.replace(amc.find(":DEGREES"), 8, "#");
  const ImportedClip r = ImportAsfAmc(asf, "t.asf", amc, "t.amc");
  EXPECT_NEAR(r.clip.channel(5)[1], 90.0f, 1e-4);
}

TEST(AsfAmc, AsfAloneIsTheRestPose) {
  const ImportedClip c = ImportAsf(kAsf, "t.asf");
  EXPECT_EQ(c.clip.frame_count, 1);
  ExpectNear(EndSitePosition(c.clip, 0), glm::dvec3(5, 10, 0) * kUnit, 1e-6);
}

void ExpectError(const std::string& asf, const std::string& amc, const std::string& fragment) {
  testing::ExpectImportError([&] { ImportAsfAmc(asf, "t.asf", amc, "t.amc"); }, fragment);
}


TEST(AsfAmc, BadInputsGiveErrors) {
  const std::string asf = kAsf, amc = kAmc;
  ExpectError(asf, testing::ReplaceOnce(amc, "lower 90", "elbow 90"), "t.amc:10: unknown bone 'elbow'");
  ExpectError(asf, testing::ReplaceOnce(amc, "upper 0 0 0", "upper 0 0"), "needs 3 values");
  ExpectError(asf, testing::ReplaceOnce(amc, "upper 0 0 0", "upper 0 0 0 0"), "more than 3 values");
  ExpectError(asf, testing::ReplaceOnce(amc, "lower 90", "lower nan"), "finite number");
  ExpectError(asf, testing::ReplaceOnce(amc, "lower 90", "lower 1e307"), "out of range");
  ExpectError(asf, testing::ReplaceOnce(amc, "\r\n2\r\n", "\r\n5\r\n"), "frame 5 follows frame 1");
  // The fuzzer's overflow: a frame number at the top of long long.
  ExpectError(asf, testing::ReplaceOnce(amc, ":DEGREES\r\n1\r\n", ":DEGREES\r\n9223372036854775807\r\n"), "t.amc:3: frame number 9223372036854775807 is out of range");
  ExpectError(asf, testing::ReplaceOnce(amc, ":DEGREES\r\n1\r\n", ":DEGREES\r\n-4\r\n"), "out of range");
  ExpectError(asf, ":FULLY-SPECIFIED\n", "no frames");
  ExpectError(testing::ReplaceOnce(asf, "    upper lower\n", ""), amc, "not connected to the root");
  ExpectError(testing::ReplaceOnce(asf, "name lower", "name upper"), amc, "duplicate bone name 'upper'");
  ExpectError(testing::ReplaceOnce(asf, "dof rz", "dof rz l"), amc, "not supported");
  ExpectError(testing::ReplaceOnce(asf, "length 10", "length -1"), amc, "negative bone length");
  ExpectError(testing::ReplaceOnce(asf, "axis 0 0 90 XYZ", "axis 0 0 90 XYQ"), amc, "axis order");
  ExpectError(testing::ReplaceOnce(asf, "direction 0 1 0", "direction 0 x 0"), amc, "t.asf:19:");
  ExpectError(testing::ReplaceOnce(asf, "root upper", "root upper upper"), amc, "two parents");
  // The fuzzer's find: an empty :hierarchy before the :bonedata left its bones unplaced.
  ExpectError(testing::ReplaceOnce(asf, ":bonedata\n", ":hierarchy\n  begin\n  end\n:bonedata\n"), amc, "second :hierarchy");
  const std::size_t h = asf.find(":hierarchy\n");
  ExpectError(testing::ReplaceOnce(asf.substr(0, h), ":bonedata\n", ":hierarchy\n  begin\n  end\n:bonedata\n"), amc,
              "not connected to the root");
}

TEST(AsfAmc, TruncatedFilesNeverCrash) {
  const std::string asf = kAsf, amc = kAmc;
  int errors = 0;
  for (std::size_t cut = 0; cut < asf.size(); ++cut) {
    try {
      ImportAsfAmc(asf.substr(0, cut), "t.asf", amc, "t.amc");
    } catch (const ImportError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, static_cast<int>(asf.size() / 2));
  for (std::size_t cut = 0; cut < amc.size(); ++cut) {
    try {
      ImportAsfAmc(asf, "t.asf", amc.substr(0, cut), "t.amc");
    } catch (const ImportError&) {
    }
  }
}

}  // namespace
}  // namespace wavanim

// ACL .acl.sjson reader and the SJSON parser under it.
#include <gtest/gtest.h>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/import/acl_sjson.h"
#include "wavanim/bake/sjson.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim {
namespace {

const char* kClip = R"(version = 1
// a comment
clip =
{
	name = "tiny"
	num_samples = 2
	sample_rate = 24
	error_threshold = 0.01
}

bones =
[
	{
		name = "root"
		parent = ""
		vertex_distance = 3.0
		bind_rotation = [ 0.0, 0.0, 0.0, 1.0 ]
	}
	{
		name = "child"
		parent = "root"
		vertex_distance = 5.0
		bind_rotation = [ 0.0, 0.0, 0.7071067811865476, 0.7071067811865476 ]
		bind_translation = [ 0.0, 10.0, 0.0 ]
	}
]

tracks =
[
	{
		name = "root"
		translations =
		[
			[ 100.0, 0.0, 0.0 ]
			[ 200.0, 0.0, 0.0 ]
		]
	}
]
)";

TEST(AclSjson, ReadsBonesBindPoseAndTracksInMetres) {
  const ImportedClip c = ImportAclSjson(kClip, "tiny.acl.sjson");
  const Skeleton& s = *c.clip.skeleton;
  ASSERT_EQ(s.joint_count(), 2);
  EXPECT_EQ(c.clip.frame_count, 2);
  EXPECT_DOUBLE_EQ(c.clip.sample_rate, 24.0);
  EXPECT_EQ(c.source.acl_error_threshold_cm, 0.01);
  EXPECT_EQ(c.source.acl_vertex_distance_cm, (std::vector<double>{3.0, 5.0}));
  EXPECT_EQ(s.channel_count(), 3);  // only the root's translation is a track
  const auto m = testing::ModelMatrices(c.clip, 1);
  EXPECT_NEAR(m[0][3].x, 2.0, 1e-6);
  EXPECT_NEAR(m[1][3].y, 0.1, 1e-6);
  // The child's bind rotation (90 deg about z) turns its x axis into y.
  EXPECT_NEAR(m[1][0].y, 1.0, 1e-6);
}

TEST(Sjson, ParsesTheDialect) {
  const SjsonValue v = ParseSjson("a = 1, b: \"x\" c = [1 2, 3] /* c */ d = { e = true f = null }", "t.sjson");
  ASSERT_EQ(v.members.size(), 4u);
  EXPECT_EQ(v.Find("a")->number, 1.0);
  EXPECT_EQ(v.Find("b")->string, "x");
  EXPECT_EQ(v.Find("c")->size(), 3u);
  EXPECT_TRUE(v.Find("d")->Find("e")->boolean);
}

void ExpectError(const std::string& text, const std::string& fragment) {
  testing::ExpectImportError([&] { ImportAclSjson(text, "bad.sjson"); }, fragment);
}


TEST(AclSjson, BadInputsGiveErrors) {
  const std::string good = kClip;
  ExpectError(testing::ReplaceOnce(good, "version = 1", "version = 7"), "unsupported ACL clip version");
  ExpectError(testing::ReplaceOnce(good, "num_samples = 2", "num_samples = 3"), "expected num_samples = 3");
  ExpectError(testing::ReplaceOnce(good, "parent = \"root\"", "parent = \"nobody\""), "parent 'nobody'");
  ExpectError(testing::ReplaceOnce(good, "name = \"child\"", "name = \"root\""), "duplicate bone name");
  ExpectError(testing::ReplaceOnce(good, "[ 200.0, 0.0, 0.0 ]", "[ 200.0, 0.0 ]"), "bad.sjson:35:");
  ExpectError(testing::ReplaceOnce(good, "[ 200.0, 0.0, 0.0 ]", "[ 200.0, nan, 0.0 ]"), "expected a value");
  ExpectError(testing::ReplaceOnce(good, "bind_rotation = [ 0.0, 0.0, 0.0, 1.0 ]", "bind_rotation = [ 0.0, 0.0, 0.0, 0.0 ]"), "zero quaternion");
  ExpectError(testing::ReplaceOnce(good, "name = \"root\"\n\t\ttranslations", "name = \"ghost\"\n\t\ttranslations"), "unknown bone 'ghost'");
  ExpectError("a = " + std::string(200, '['), "nesting deeper");
  // Beyond float range (found by the fuzzer: loaded, then not a valid clip).
  ExpectError(testing::ReplaceOnce(good, "[ 200.0, 0.0, 0.0 ]", "[ 2e300, 0.0, 0.0 ]"), "out of range");
  ExpectError(testing::ReplaceOnce(good, "bind_translation = [ 0.0, 10.0, 0.0 ]", "bind_translation = [ 0.0, 1e300, 0.0 ]"), "out of range");
  const ImportedClip big_quaternion = ImportAclSjson(
      testing::ReplaceOnce(good, "[ 0.0, 0.0, 0.0, 1.0 ]", "[ 0.0, 0.0, 0.0, 1e300 ]"), "big.sjson");
  EXPECT_EQ(big_quaternion.clip.skeleton->joints[0].rest.rotation.w, 1.0f);
  ExpectError("version = 1\nclip = { name = \"x\"", "missing '}'");
}

TEST(AclSjson, TruncatedFilesNeverCrash) {
  // A cut between whole top-level sections can leave a valid clip (without
  // tracks, say); every other cut is an error, and none may crash.
  const std::string good = kClip;
  int errors = 0;
  for (std::size_t cut = 0; cut < good.size(); ++cut) {
    try {
      ImportAclSjson(good.substr(0, cut), "cut.sjson");
    } catch (const ImportError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, static_cast<int>(good.size() * 3 / 4));
}

}  // namespace
}  // namespace wavanim

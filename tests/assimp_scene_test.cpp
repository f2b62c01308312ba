// The Assimp path (FBX, Collada: docs/formats.md#fbx) on scenes written
// here: a Collada file with an animated three-joint chain imports as the
// joints' positions say, in Y up whatever the file's up axis; bad input
// (garbage, truncated, nothing animated) is refused naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "test_support.h"
#include "wavanim/bake/import/assimp_scene.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/ik/fk_jacobian.h"

namespace wavanim {
namespace {

// Row-major 4x4 of a turn by `degrees` about +Z with a translation.
std::string Matrix(double degrees, double tx, double ty, double tz) {
  const double a = degrees * std::acos(-1.0) / 180.0, c = std::cos(a), s = std::sin(a);
  char text[256];
  std::snprintf(text, sizeof text, "%.9f %.9f 0 %.9f %.9f %.9f 0 %.9f 0 0 1 %.9f 0 0 0 1", c, -s, tx, s, c, ty, tz);
  return text;
}

// hips at `hips` (static), upper 0.5 above it turning 0, 45, 90 degrees
// about +Z at 0, 0.5, 1 s, tip 0.5 along upper's +Y (keyed, constant).
std::string ColladaChain(const std::string& up_axis, const std::string& hips, bool animated = true) {
  auto channel = [](const std::string& id, const std::string& target, const std::string& matrices) {
    return "<animation id=\"" + id + "\">"
           "<source id=\"" + id + "-in\"><float_array id=\"" + id + "-in-a\" count=\"3\">0 0.5 1</float_array><technique_common>"
           "<accessor source=\"#" + id + "-in-a\" count=\"3\" stride=\"1\"><param name=\"TIME\" type=\"float\"/></accessor></technique_common></source>"
           "<source id=\"" + id + "-out\"><float_array id=\"" + id + "-out-a\" count=\"48\">" + matrices + "</float_array><technique_common>"
           "<accessor source=\"#" + id + "-out-a\" count=\"3\" stride=\"16\"><param name=\"TRANSFORM\" type=\"float4x4\"/></accessor></technique_common></source>"
           "<source id=\"" + id + "-i\"><Name_array id=\"" + id + "-i-a\" count=\"3\">LINEAR LINEAR LINEAR</Name_array><technique_common>"
           "<accessor source=\"#" + id + "-i-a\" count=\"3\" stride=\"1\"><param name=\"INTERPOLATION\" type=\"name\"/></accessor></technique_common></source>"
           "<sampler id=\"" + id + "-s\"><input semantic=\"INPUT\" source=\"#" + id + "-in\"/><input semantic=\"OUTPUT\" source=\"#" + id + "-out\"/>"
           "<input semantic=\"INTERPOLATION\" source=\"#" + id + "-i\"/></sampler>"
           "<channel source=\"#" + id + "-s\" target=\"" + target + "/transform\"/></animation>";
  };
  const std::string tip = Matrix(0, 0, 0.5, 0);
  return "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">"
         "<asset><unit meter=\"1\"/><up_axis>" + up_axis + "</up_axis></asset>" +
         (animated ? "<library_animations>" + channel("a1", "upper", Matrix(0, 0, 0.5, 0) + " " + Matrix(45, 0, 0.5, 0) + " " + Matrix(90, 0, 0.5, 0)) +
                         channel("a2", "tip", tip + " " + tip + " " + tip) + "</library_animations>"
                   : std::string()) +
         "<library_visual_scenes><visual_scene id=\"scene\">"
         "<node id=\"hips\" name=\"hips\" type=\"NODE\"><matrix sid=\"transform\">" + hips + "</matrix>"
         "<node id=\"upper\" name=\"upper\" type=\"NODE\"><matrix sid=\"transform\">" + Matrix(0, 0, 0.5, 0) + "</matrix>"
         "<node id=\"tip\" name=\"tip\" type=\"NODE\"><matrix sid=\"transform\">" + tip + "</matrix></node></node></node>"
         "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#scene\"/></scene></COLLADA>";
}

glm::dvec3 JointAt(const ImportedClip& clip, const std::string& joint, int frame) {
  FkJacobian fk(*clip.clip.skeleton);
  fk.SetPose(clip.clip.FrameValues(frame));
  const int j = clip.clip.skeleton->FindJoint(joint);
  EXPECT_GE(j, 0) << joint;
  return j >= 0 ? fk.PointPosition(j) : glm::dvec3(0.0);
}

TEST(AssimpScene, AColladaChainImportsWhereItsTransformsPutIt) {
  const ImportedClip clip = ImportAssimpScene(ColladaChain("Y_UP", Matrix(0, 0, 1, 0)), "chain.dae", "dae");
  EXPECT_EQ(clip.source.format, SourceFormat::kCollada);
  ASSERT_EQ(clip.clip.frame_count, 3);  // keys every 0.5 s: 2 Hz
  EXPECT_DOUBLE_EQ(clip.clip.sample_rate, 2.0);
  const double h = std::sqrt(0.125);
  const glm::dvec3 expected[3] = {{0.0, 2.0, 0.0}, {-h, 1.5 + h, 0.0}, {-0.5, 1.5, 0.0}};
  for (int f = 0; f < 3; ++f) {
    EXPECT_LT(glm::length(JointAt(clip, "upper", f) - glm::dvec3(0.0, 1.5, 0.0)), 1e-6) << f;
    EXPECT_LT(glm::length(JointAt(clip, "tip", f) - expected[f]), 1e-6) << f;
  }
}

TEST(AssimpScene, AZUpFileComesInYUp) {
  // The same chain with its hips 1 m up Z in a Z-up file: 1 m up Y here.
  const ImportedClip clip = ImportAssimpScene(ColladaChain("Z_UP", "1 0 0 0 0 0 -1 0 0 1 0 1 0 0 0 1"), "z.dae", "dae");
  EXPECT_LT(glm::length(JointAt(clip, "hips", 0) - glm::dvec3(0.0, 1.0, 0.0)), 1e-6);
}

TEST(AssimpScene, BadInputIsRefusedNamingTheFile) {
  auto error_of = [](const std::string& bytes, const std::string& name, const std::string& hint) {
    try {
      ImportAssimpScene(bytes, name, hint);
    } catch (const ImportError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string garbage = error_of(std::string(200, '\x7f') + "Kaydara FBX Binary", "garbage.fbx", "fbx");
  EXPECT_NE(garbage.find("garbage.fbx"), std::string::npos) << garbage;
  EXPECT_NE(garbage.find("Assimp cannot read it"), std::string::npos) << garbage;
  const std::string whole = ColladaChain("Y_UP", Matrix(0, 0, 1, 0));
  const std::string truncated = error_of(whole.substr(0, whole.size() / 2), "half.dae", "dae");
  EXPECT_NE(truncated.find("half.dae"), std::string::npos) << truncated;
  const std::string still = error_of(ColladaChain("Y_UP", Matrix(0, 0, 1, 0), false), "still.dae", "dae");
  EXPECT_NE(still.find("still.dae"), std::string::npos) << still;
  EXPECT_NE(still.find("nothing to import"), std::string::npos) << still;
  EXPECT_NE(error_of("", "empty.fbx", "fbx").find("empty.fbx"), std::string::npos);
}

class AssimpSceneFiles : public testing::ScratchDirTest {};

// Through ImportClip by extension, as every command reads clips.
TEST_F(AssimpSceneFiles, ImportClipReadsDaeFiles) {
  {
    std::ofstream f(Path("chain.dae"));
    f << ColladaChain("Y_UP", Matrix(0, 0, 1, 0));
  }
  const ImportedClip clip = ImportClip(Path("chain.dae"));
  EXPECT_EQ(clip.clip.skeleton->joint_count(), 3);
  EXPECT_EQ(AssimpAnimationNames(Path("chain.dae")).size(), 1u);
}

}  // namespace
}  // namespace wavanim

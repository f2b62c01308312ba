#include "wavanim/synthesis/sensor_layout.h"

#include <array>
#include <cctype>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "wavanim/base/error.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

namespace {

constexpr std::array<std::array<std::string_view, 7>, kSensorKindCount> kAxes = {{
    {"ax", "ay", "az", "", "", "", ""},
    {"gx", "gy", "gz", "", "", "", ""},
    {"px", "py", "pz", "qw", "qx", "qy", "qz"},
}};

bool ValidName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

// The rest offset of a joint's first child joint (or end site): the bone.
glm::dvec3 BoneVector(const Skeleton& s, int joint) {
  for (int c = joint + 1; c < s.joint_count(); ++c)
    if (s.joints[c].parent == joint) return glm::dvec3(s.joints[c].rest.translation);
  for (const EndSite& e : s.end_sites)
    if (e.parent == joint) return glm::dvec3(e.offset);
  return glm::dvec3(0.0);
}

}  // namespace

std::string_view SensorKindName(SensorKind kind) {
  switch (kind) {
    case SensorKind::kAccelerometer: return "accelerometer";
    case SensorKind::kGyroscope: return "gyroscope";
    case SensorKind::kTracker: return "tracker";
  }
  return "?";
}

int SensorChannelCount(SensorKind kind) { return kind == SensorKind::kTracker ? 7 : 3; }

std::string_view SensorAxisName(SensorKind kind, int axis) { return kAxes[static_cast<int>(kind)][axis]; }

int SensorLayout::channel_count() const {
  int n = 0;
  for (const SensorMount& m : sensors) n += SensorChannelCount(m.kind);
  return n;
}

std::vector<std::string> SensorLayout::ChannelNames() const {
  std::vector<std::string> names;
  for (const SensorMount& m : sensors)
    for (int a = 0; a < SensorChannelCount(m.kind); ++a) names.push_back(m.name + "." + std::string(SensorAxisName(m.kind, a)));
  return names;
}

std::string SensorLayout::Validate() const {
  if (sensors.empty()) return "the layout has no sensors";
  std::set<std::string> seen;
  for (const SensorMount& m : sensors) {
    if (!ValidName(m.name)) return "sensor name '" + ElideForMessage(m.name, 80) + "' is not 1-64 characters of [A-Za-z0-9_-]";
    if (!seen.insert(m.name).second) return "sensor name '" + m.name + "' is used twice";
    if (m.joint.empty()) return "sensor " + m.name + " names no joint";
    const double n = glm::length(m.orientation);
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3) return "sensor " + m.name + ": orientation is not a unit quaternion";
    if (!std::isfinite(m.offset.x) || !std::isfinite(m.offset.y) || !std::isfinite(m.offset.z)) return "sensor " + m.name + ": offset is not finite";
  }
  return {};
}

std::vector<int> SensorLayout::ResolveJoints(const Skeleton& skeleton) const {
  std::vector<int> joints;
  for (const SensorMount& m : sensors) {
    const int j = skeleton.FindJoint(m.joint);
    if (j < 0) throw Error("sensor " + m.name + " is mounted on joint '" + ElideForMessage(m.joint, 80) + "', which the skeleton does not have");
    joints.push_back(j);
  }
  return joints;
}

SensorLayout DefaultAccelerometerLayout(const Skeleton& skeleton) {
  struct Limb {
    HumanoidBone bone;
    std::string_view name;
  };
  // Arms first, as the paper lists its Wii remotes, then the nunchucks on the legs.
  constexpr std::array<Limb, 4> kLimbs = {{{HumanoidBone::kForeArm, "forearm"},
                                           {HumanoidBone::kUpperArm, "upper_arm"},
                                           {HumanoidBone::kShin, "shin"},
                                           {HumanoidBone::kThigh, "thigh"}}};
  SensorLayout layout;
  for (const Limb& limb : kLimbs) {
    const std::array<int, 2> sides = FindHumanoidBone(skeleton, limb.bone);
    for (int side = 0; side < 2; ++side) {
      const std::string name = std::string(side == 0 ? "l_" : "r_") + std::string(limb.name);
      if (sides[side] < 0)
        throw Error("the default sensor layout needs the " + name + " joint, which the skeleton's joint names do not identify (pass --layout)");
      SensorMount m;
      m.name = name;
      m.joint = skeleton.joints[sides[side]].name;
      m.offset = 0.5 * BoneVector(skeleton, sides[side]);
      layout.sensors.push_back(m);
    }
  }
  return layout;
}

SensorLayout ParseSensorLayout(std::string_view text, const std::string& file) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw ImportError(file, "", std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("sensors") || !doc["sensors"].is_array()) throw ImportError(file, "", "expected an object with a \"sensors\" array");
  SensorLayout layout;
  const nlohmann::json& sensors = doc["sensors"];
  if (sensors.size() > 256) throw ImportError(file, "sensors", "more than 256 sensors");
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const std::string where = "sensors[" + std::to_string(i) + "]";
    const nlohmann::json& s = sensors[i];
    auto text_field = [&](const char* key) {
      if (!s.is_object() || !s.contains(key) || !s[key].is_string()) throw ImportError(file, where, std::string("expected a string \"") + key + "\"");
      return s[key].get<std::string>();
    };
    auto numbers = [&](const char* key, std::size_t n) {
      std::vector<double> v;
      if (!s.contains(key)) return v;
      if (!s[key].is_array() || s[key].size() != n) throw ImportError(file, where + "." + key, "expected " + std::to_string(n) + " numbers");
      for (const auto& x : s[key]) {
        if (!x.is_number() || !std::isfinite(x.get<double>())) throw ImportError(file, where + "." + key, "expected finite numbers");
        v.push_back(x.get<double>());
      }
      return v;
    };
    SensorMount m;
    m.name = text_field("name");
    m.joint = text_field("joint");
    const std::string kind = s.contains("kind") ? text_field("kind") : "accelerometer";
    bool known = false;
    for (int k = 0; k < kSensorKindCount; ++k)
      if (kind == SensorKindName(static_cast<SensorKind>(k))) m.kind = static_cast<SensorKind>(k), known = true;
    if (!known) throw ImportError(file, where + ".kind", "unknown sensor kind '" + ElideForMessage(kind, 40) + "' (accelerometer, gyroscope or tracker)");
    if (const auto o = numbers("offset", 3); !o.empty()) m.offset = {o[0], o[1], o[2]};
    if (const auto q = numbers("orientation", 4); !q.empty()) m.orientation = glm::dquat(q[0], q[1], q[2], q[3]);
    layout.sensors.push_back(m);
  }
  if (std::string e = layout.Validate(); !e.empty()) throw ImportError(file, "sensors", e);
  return layout;
}

SensorLayout ReadSensorLayout(const std::string& path) { return ParseSensorLayout(ReadFileBytes(path, 16u << 20), path); }

std::string SensorLayoutJson(const SensorLayout& layout) {
  nlohmann::ordered_json sensors = nlohmann::ordered_json::array();
  for (const SensorMount& m : layout.sensors)
    sensors.push_back({{"name", m.name},
                       {"joint", m.joint},
                       {"kind", std::string(SensorKindName(m.kind))},
                       {"offset", {m.offset.x, m.offset.y, m.offset.z}},
                       {"orientation", {m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z}}});
  nlohmann::ordered_json doc;
  doc["sensors"] = sensors;
  return doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace wavanim

#include "wavanim/bake/pose_request.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "wavanim/base/error.h"
#include "wavanim/ik/fk_jacobian.h"

namespace wavanim {
namespace {

using Json = nlohmann::json;

class RequestReader {
 public:
  RequestReader(std::string_view text, const std::string& name, const Skeleton& skeleton, std::span<const float> current)
      : path_(name), skeleton_(skeleton), current_(current) {
    try {
      root_ = Json::parse(text);
    } catch (const Json::parse_error& e) {
      throw ImportError(name, "byte " + std::to_string(e.byte), "not valid JSON");
    }
    if (!root_.is_object()) Fail("", "the request must be a JSON object");
  }

  void ReadInto(PoserOptions& options, std::vector<Constraint>& constraints) {
    if (root_.contains("camera")) {
      const Json& cam = root_["camera"];
      const auto vp = Numbers(cam, "camera", "view_projection", 16);
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) options.camera.view_projection[c][r] = vp[c * 4 + r];
      const auto viewport = Numbers(cam, "camera", "viewport", 4);
      options.camera.viewport = glm::dvec4(viewport[0], viewport[1], viewport[2], viewport[3]);
    }
    if (root_.contains("weights")) {
      const Json& w = root_["weights"];
      if (!w.is_object()) Fail("weights", "must be an object");
      const std::pair<const char*, double*> fields[] = {{"point", &options.weights.point},     {"distance", &options.weights.distance},
                                                        {"orientation", &options.weights.orientation}, {"fixed", &options.weights.fixed},
                                                        {"look_at", &options.weights.look_at}, {"depth", &options.weights.depth},
                                                        {"prior", &options.weights.prior}};
      for (const auto& [name, target] : fields)
        if (w.contains(name)) *target = Number(w, "weights", name);
    }
    if (!root_.contains("constraints") || !root_["constraints"].is_array()) Fail("constraints", "an array of constraints is required");
    FkJacobian fk(skeleton_);
    fk.SetPose(current_);
    const Json& list = root_["constraints"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "constraints[" + std::to_string(i) + "]";
      const Json& j = list[i];
      if (!j.is_object()) Fail(where, "must be an object");
      Constraint c;
      const std::string type = String(j, where, "type");
      if (type == "point") c.type = ConstraintType::kPoint;
      else if (type == "distance") c.type = ConstraintType::kDistance;
      else if (type == "orientation") c.type = ConstraintType::kOrientation;
      else if (type == "fixed") c.type = ConstraintType::kFixed;
      else if (type == "look_at") c.type = ConstraintType::kLookAt;
      else if (type == "depth") c.type = ConstraintType::kDepth, c.space = ConstraintSpace::kScreen;
      else Fail(where + ".type", "unknown type '" + type + "' (point, distance, orientation, fixed, look_at, depth)");
      if (j.contains("space")) {
        const std::string space = String(j, where, "space");
        if (space == "screen") c.space = ConstraintSpace::kScreen;
        else if (space == "world") c.space = ConstraintSpace::kWorld;
        else Fail(where + ".space", "must be world or screen");
      }
      c.a = Point(j, where, "joint", "offset");
      if (c.type == ConstraintType::kDistance || c.type == ConstraintType::kOrientation) c.b = Point(j, where, "joint_b", "offset_b");
      const int target_size = c.space == ConstraintSpace::kScreen ? 2 : 3;
      if (c.type == ConstraintType::kFixed && !j.contains("target")) {
        c.target = fk.PointPosition(c.a.joint, c.a.offset);  // where the point is now
      } else if (c.type == ConstraintType::kPoint || c.type == ConstraintType::kFixed || c.type == ConstraintType::kLookAt) {
        const auto t = Numbers(j, where, "target", target_size);
        c.target = glm::dvec3(t[0], t[1], target_size == 3 ? t[2] : 0.0);
      }
      if (c.type == ConstraintType::kDistance) c.distance = Number(j, where, "distance");
      if (c.type == ConstraintType::kDepth) {
        if (!root_.contains("camera")) Fail(where, "a depth constraint needs the camera");
        if (j.contains("depth")) c.distance = Number(j, where, "depth");
        else c.distance = CameraDepth(options.camera, fk.PointPosition(c.a.joint, c.a.offset));  // where it is now
      }
      if (c.type == ConstraintType::kOrientation) {
        const auto d = Numbers(j, where, "direction", target_size);
        c.direction = glm::dvec3(d[0], d[1], target_size == 3 ? d[2] : 0.0);
      }
      if (c.type == ConstraintType::kLookAt && j.contains("axis")) {
        const auto a = Numbers(j, where, "axis", 3);
        c.axis = glm::dvec3(a[0], a[1], a[2]);
      }
      if (j.contains("weight")) c.weight = Number(j, where, "weight");
      if (const std::string problem = ValidateConstraint(c, skeleton_.joint_count()); !problem.empty()) Fail(where, problem);
      constraints.push_back(c);
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const { throw ImportError(path_, where, what); }
  double Number(const Json& j, const std::string& where, const char* key) const {
    if (!j.contains(key) || !j[key].is_number()) Fail(where + "." + key, "a number is required");
    const double v = j[key].get<double>();
    if (!std::isfinite(v)) Fail(where + "." + key, "not finite");
    return v;
  }
  std::vector<double> Numbers(const Json& j, const std::string& where, const char* key, std::size_t n) const {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != n)
      Fail(where + "." + key, "an array of " + std::to_string(n) + " numbers is required");
    std::vector<double> out;
    for (const Json& v : j[key]) {
      if (!v.is_number() || !std::isfinite(v.get<double>())) Fail(where + "." + key, "must hold finite numbers");
      out.push_back(v.get<double>());
    }
    return out;
  }
  std::string String(const Json& j, const std::string& where, const char* key) const {
    if (!j.contains(key) || !j[key].is_string()) Fail(where + "." + key, "a string is required");
    return j[key].get<std::string>();
  }
  BodyPoint Point(const Json& j, const std::string& where, const char* joint_key, const char* offset_key) const {
    BodyPoint p;
    const std::string name = String(j, where, joint_key);
    p.joint = skeleton_.FindJoint(name);
    if (p.joint < 0) Fail(where + "." + joint_key, "unknown joint '" + name + "'");
    if (j.contains(offset_key)) {
      const auto o = Numbers(j, where, offset_key, 3);
      p.offset = glm::dvec3(o[0], o[1], o[2]);
    }
    return p;
  }

  std::string path_;
  const Skeleton& skeleton_;
  std::span<const float> current_;
  Json root_;
};

}  // namespace

void ReadPoseRequest(std::string_view json, const std::string& name, const Skeleton& skeleton, std::span<const float> current,
                     PoserOptions& options, std::vector<Constraint>& constraints) {
  RequestReader(json, name, skeleton, current).ReadInto(options, constraints);
}

}  // namespace wavanim

// wavanim pose: one MAP solve from a JSON constraint file (docs/poser.md#constraint-files).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "pose_inputs.h"
#include "prior_rig_solve.h"
#include "wavanim/bake/default_assets.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/ik/poser.h"
#include "wavanim/ik/solver_skeleton.h"
#include "wavanim/pose_prior/prior_asset.h"

namespace wavanim::cli {

namespace {

using Json = nlohmann::json;

class ConstraintFile {
 public:
  ConstraintFile(const std::string& path, const Skeleton& skeleton, std::span<const float> current)
      : path_(path), skeleton_(skeleton), current_(current) {
    try {
      root_ = Json::parse(ReadFileBytes(path));
    } catch (const Json::parse_error& e) {
      throw ImportError(path, "byte " + std::to_string(e.byte), "not valid JSON");
    }
    if (!root_.is_object()) Fail("", "the file must hold a JSON object");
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
    if (constraints.empty()) Fail("constraints", "the constraint set is empty");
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

int Pose(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"prior", "skeleton", "constraints", "output", "frame", "prior-weight", "iterations", "starts", "map"});
  const Arguments args(argv, valued, {"no-prior-start"});
  if (args.help()) {
    std::printf(
        "usage: wavanim pose --skeleton CLIP --constraints C.json [--prior P.wprior|none] [--frame F] [-o OUT]\n"
        "                    [--prior-weight W] [--iterations N] [--starts N] [--no-prior-start] [--map RIG=PRIOR,...]\n\n"
        "One MAP solve (docs/poser.md). CLIP gives the skeleton and, at --frame (default 0), the current pose;\n"
        "C.json the constraints (format in docs/poser.md#constraint-files). The solve starts from each of the\n"
        "--starts (default 3) prior component means of lowest constraint energy (each mean's root first moved\n"
        "onto the 3D point targets) and keeps the solution of lowest energy; or it starts from the current pose\n"
        "with --no-prior-start.\n"
        "A rig with quaternion joints (glTF) is posed through ball joints about its current rotations; a prior of\n"
        "another skeleton through the skeleton it was trained on, retargeted (docs/poser.md#other-rigs); --map pairs\n"
        "rig joints with the prior's where the names do not (RIG=PRIOR, e.g. node2=root).\n"
        "Without --prior: the default prior ($WAVANIM_PRIOR, else share/wavanim/default.wprior beside the tool's\n"
        "folder, which scripts/train_default_prior.sh writes; docs/poser.md#default-prior); --prior none: plain IK.\n"
        "OUT: .bvh or .glb (a one-frame clip) or .json (channel values and solver status; default: stdout).\n\n%s",
        kImportOptionsHelp);
    return 0;
  }
  const auto skeleton_path = args.value("skeleton"), constraints_path = args.value("constraints");
  if (!skeleton_path || !constraints_path) throw UsageError("--skeleton and --constraints are required");
  ImportedClip clip = ImportClip(*skeleton_path, ImportOptionsFrom(args));
  const int frame = static_cast<int>(args.number("frame", 0));
  if (frame < 0 || frame >= clip.clip.frame_count) throw UsageError("--frame is outside the clip");
  const std::vector<float> rig_current = clip.clip.FrameValues(frame);
  // A rig with quaternion joints (glTF, FBX) is solved through ball joints about its current pose.
  const SolverSkeleton solver(*clip.clip.skeleton, rig_current);
  const std::vector<float>& current = solver.current();
  // The prior: --prior P, none with --prior none, else the default prior
  // when one is installed (docs/poser.md#default-prior).
  std::shared_ptr<const PriorAsset> prior;
  std::optional<std::string> prior_path = args.value("prior");
  if (!prior_path)
    if (const auto found = DefaultPriorPath()) prior_path = found->string();
  if (prior_path && *prior_path != "none") {
    prior = std::make_shared<PriorAsset>(ReadPriorAssetFile(*prior_path));
    std::fprintf(stderr, "prior: %s%s\n", prior_path->c_str(), args.value("prior") ? "" : " (the default prior)");
  } else {
    std::fprintf(stderr, "no prior: plain IK%s\n", prior_path ? "" : " (no default prior installed: scripts/train_default_prior.sh trains one)");
  }
  PoserOptions options;
  options.lm.max_iterations = static_cast<int>(args.number("iterations", LmOptions{}.max_iterations));
  std::vector<Constraint> constraints;
  ConstraintFile(*constraints_path, *solver.skeleton(), current).ReadInto(options, constraints);
  options.weights.prior = args.number("prior-weight", options.weights.prior);
  const int starts = static_cast<int>(args.number("starts", kDefaultColdStarts));
  if (starts < 1) throw UsageError("--starts must be at least 1");
  // A prior of another skeleton serves this rig through its training skeleton (docs/poser.md#other-rigs).
  const bool other_rig = prior && !PoseLayout::FromSkeleton(*solver.skeleton()).SameLayout(prior->layout);
  PoseSolution sol;
  if (other_rig) {
    std::vector<std::pair<std::string, std::string>> pairs;  // --map RIG=PRIOR,...
    if (const auto map = args.value("map"))
      for (const std::string& pair : SplitList(*map)) {
        const auto eq = pair.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size()) throw UsageError("--map: expected RIG=PRIOR, got '" + pair + "'");
        pairs.emplace_back(pair.substr(0, eq), pair.substr(eq + 1));
      }
    const PriorRigSolve through = SolveThroughPriorSkeleton(clip.clip.skeleton, rig_current, constraints, prior, options, starts, pairs);
    std::fprintf(stderr, "solved on the prior's skeleton (%d joints paired, scale %.3f; -ln p %.2f), finished on the rig\n", through.mapped_joints,
                 through.scale, through.on_prior.prior_energy);
    sol = through.refined;
    sol.prior_energy = through.on_prior.prior_energy;
    sol.values = through.values;
  } else {
    Poser poser(solver.skeleton(), prior);
    poser.SetConstraints(constraints);
    sol = args.flag("no-prior-start") ? poser.Solve(current, options) : poser.SolveCold(current, options, starts);
    sol.values = solver.ToRig(sol.values);
  }
  bool finite = std::isfinite(sol.energy) && std::isfinite(sol.prior_energy);
  for (const double v : sol.values) finite = finite && std::isfinite(v);
  if (!finite) throw Error("the solve gave a non-finite pose or energy: the prior or the constraints hold values out of range");

  nlohmann::ordered_json report;
  report["status"] = LmStatusName(sol.lm.status);
  report["iterations"] = sol.lm.iterations;
  report["energy"] = sol.energy;
  report["prior_energy"] = sol.prior_energy;
  report["max_point_residual_mm"] = sol.max_point_residual_mm;
  nlohmann::ordered_json channels = nlohmann::ordered_json::array();
  const Skeleton& s = *clip.clip.skeleton;
  for (int c = 0; c < s.channel_count(); ++c)
    channels.push_back({{"joint", s.joints[s.channels[c].joint].name}, {"channel", ChannelTypeName(s.channels[c].type)}, {"value", sol.values[c]}});
  report["channels"] = channels;
  const std::string output = args.value("output").value_or("");
  std::string ext = std::filesystem::path(output).extension().string();
  if (output.empty()) {
    std::printf("%s\n", JsonText(report).c_str());
  } else if (ext == ".json") {
    WriteFileAtomically(output, JsonText(report) + "\n");
  } else {
    clip.clip.Allocate(1);
    for (int c = 0; c < s.channel_count(); ++c) clip.clip.channel(c)[0] = sol.values[c];
    for (const std::string& w : ExportClip(clip, output)) std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  std::fprintf(stderr, "%s after %d iterations: largest point miss %.2f mm, -ln p %.2f\n", LmStatusName(sol.lm.status), sol.lm.iterations,
               sol.max_point_residual_mm, sol.prior_energy);
  return 0;
}

}  // namespace wavanim::cli

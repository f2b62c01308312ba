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
#include "wavanim/bake/pose_request.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/ik/poser.h"
#include "wavanim/ik/solver_skeleton.h"
#include "wavanim/pose_prior/prior_asset.h"

namespace wavanim::cli {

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
  ReadPoseRequest(ReadFileBytes(*constraints_path), *constraints_path, *solver.skeleton(), current, options, constraints);
  if (constraints.empty()) throw ImportError(*constraints_path, "constraints", "the constraint set is empty");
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

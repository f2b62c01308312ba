// `wavanim bake`: clips -> .wclip assets (docs/compression.md).
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "wavanim/bake/atomic_file.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/import/import.h"

namespace wavanim::cli {

namespace {

const char* kBakeHelp =
    "usage: wavanim bake IN -o OUT.wclip [--max-error CM | --ep CM | --ratio R] [options] [import options]\n\n"
    "Compresses a clip (BVH, ASF/AMC, glTF, ACL sjson) into a wavelet clip asset.\n"
    "Target (one of):\n"
    "  --max-error CM   max virtual-vertex error (default 0.01 cm; ACL clips: their error_threshold)\n"
    "  --ep CM          positional distortion e_p\n"
    "  --ratio R        compression ratio against frames x channels x 4 bytes\n"
    "Options:\n"
    "  --selection standard|optimized   one global tolerance, or then per-signal coarsening (default)\n"
    "  --shell CM        shell distance of the virtual vertices (default 3; ACL clips: their vertex_distance)\n"
    "  --levels N        wavelet levels (default 3, at most 7)\n"
    "  --joint-error NAME=SCALE[,NAME=SCALE...]  per-joint (and subtree) error multipliers\n"
    "  --strip-skeleton  leave the skeleton section out (the engine binds by hash)\n"
    "  --foot-ik         store foot-correction signals, applied by two-bone IK at decode\n"
    "  --foot NAME[,NAME...]  the feet to correct (default: detected by name)\n"
    "  --foot-error CM   max error of the correction signals (default: the global tolerance)\n"
    "  --report FILE.json  write the bake report\n";

std::vector<std::pair<std::string, double>> ParseJointErrors(const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--joint-error: expected NAME=SCALE, got '" + item + "'");
    char* end = nullptr;
    const double v = std::strtod(item.c_str() + eq + 1, &end);
    if (end == item.c_str() + eq + 1 || *end != '\0' || !(v > 0)) throw UsageError("--joint-error: bad scale in '" + item + "'");
    out.emplace_back(item.substr(0, eq), v);
  }
  return out;
}

}  // namespace

BakeSettings BakeSettingsFrom(const Arguments& args, const ImportedClip& clip) {
  BakeSettings s;
  int targets = 0;
  if (args.value("max-error")) s.target = BakeTarget::kMaxVirtualVertexError, s.value = args.number("max-error", 0), ++targets;
  if (args.value("ep")) s.target = BakeTarget::kPositionalDistortion, s.value = args.number("ep", 0), ++targets;
  if (args.value("ratio")) s.target = BakeTarget::kRatio, s.value = args.number("ratio", 0), ++targets;
  if (targets > 1) throw UsageError("give one of --max-error, --ep, --ratio");
  if (targets == 0 && clip.source.acl_error_threshold_cm) s.value = *clip.source.acl_error_threshold_cm;
  if (!(s.value > 0)) throw UsageError("the target must be positive");
  const std::string selection = args.value("selection").value_or("optimized");
  if (selection == "standard") s.selection = Selection::kStandard;
  else if (selection != "optimized") throw UsageError("--selection must be standard or optimized");
  s.shell_cm = args.number("shell", 3.0);
  if (!args.value("shell") && !clip.source.acl_vertex_distance_cm.empty()) s.per_joint_shell_cm = clip.source.acl_vertex_distance_cm;
  s.levels = static_cast<int>(args.number("levels", 3));
  if (s.levels < 0 || s.levels > 7) throw UsageError("--levels must be in [0, 7]");
  if (auto j = args.value("joint-error")) s.joint_error_scale = ParseJointErrors(*j);
  s.embed_skeleton = !args.flag("strip-skeleton");
  s.source_unit_in_metres = clip.source.unit_in_metres;
  if (args.flag("foot-ik") || args.value("foot")) {
    const Skeleton& skeleton = *clip.clip.skeleton;
    if (auto names = args.value("foot")) {
      std::stringstream in(*names);
      std::string name;
      while (std::getline(in, name, ',')) {
        const int j = skeleton.FindJoint(name);
        if (j < 0) throw UsageError("--foot: no joint named '" + name + "'");
        if (std::string why = CheckFootChain(skeleton, j); !why.empty()) throw UsageError("--foot: " + why);
        s.foot_joints.push_back(j);
      }
    } else {
      s.foot_joints = DetectFeet(skeleton);
      if (s.foot_joints.empty()) throw UsageError("--foot-ik: no joint is named like a foot; name them with --foot");
    }
    s.foot_error_cm = args.number("foot-error", 0.0);
  }
  return s;
}

std::string BakeReportJson(const ImportedClip& clip, const BakeSettings& settings, const BakeResult& r) {
  nlohmann::ordered_json j;
  j["input"] = clip.source.path;
  j["frames"] = clip.clip.frame_count;
  j["channels"] = clip.clip.channel_count();
  j["animated_channels"] = r.animated_signals;
  j["constant_signals"] = r.constant_signals;
  j["dropped_signals"] = r.dropped_signals;
  j["sample_rate"] = clip.clip.sample_rate;
  j["raw_bytes"] = RawClipBytes(clip.clip);
  j["compressed_bytes"] = r.bytes.size();
  j["ratio"] = RawClipBytes(clip.clip) / static_cast<double>(r.bytes.size());
  j["target"] = settings.target == BakeTarget::kRatio ? "ratio" : settings.target == BakeTarget::kPositionalDistortion ? "ep_cm" : "max_vv_error_cm";
  j["target_value"] = settings.value;
  j["target_met"] = r.target_met;
  j["selection"] = settings.selection == Selection::kStandard ? "standard" : "optimized";
  j["ep_cm"] = r.error.positional_distortion_cm;
  j["max_joint_error_cm"] = r.error.max_joint_error_cm;
  j["max_vv_error_cm"] = r.error.max_virtual_vertex_error_cm;
  j["tolerance_cm"] = r.tolerance_cm;
  j["evaluations"] = r.evaluations;
  j["bake_ms"] = r.bake_ms;
  j["foot_ik"] = !settings.foot_joints.empty();
  j["foot_contact_frames"] = r.foot_contact.contact_frames;
  j["foot_contact_error_cm"] = r.foot_contact.mean_error_cm;
  j["foot_contact_max_error_cm"] = r.foot_contact.max_error_cm;
  return j.dump(2);
}

int Bake(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  for (const char* v : {"output", "max-error", "ep", "ratio", "selection", "shell", "levels", "joint-error", "report", "foot", "foot-error", "threads"}) valued.insert(v);
  const Arguments args(argv, valued, {"strip-skeleton", "quiet", "foot-ik"});
  if (args.help()) {
    std::printf("%s\n%s", kBakeHelp, kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected one input clip");
  const auto output = args.value("output");
  if (!output) throw UsageError("-o OUT.wclip is required");
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  const BakeSettings settings = BakeSettingsFrom(args, clip);
  const BakeResult result = BakeWaveletClip(clip.clip, settings);
  WriteFileAtomically(*output, result.bytes);
  const std::string report = BakeReportJson(clip, settings, result);
  if (auto path = args.value("report")) WriteFileAtomically(*path, report + "\n");
  if (!args.flag("quiet")) std::printf("%s\n", report.c_str());
  if (!result.target_met) {
    std::fprintf(stderr, "wavanim bake: %s: the target was not met (best result written)\n", clip.source.path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace wavanim::cli

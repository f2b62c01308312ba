// `wavanim bake`: clips -> .wclip assets (docs/compression.md).
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/folder_walk.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/codec/annotated_bake.h"
#include "wavanim/bake/events_json.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/import/import.h"

namespace wavanim::cli {

namespace {

const char* kBakeHelp =
    "usage: wavanim bake IN -o OUT.wclip [--max-error CM | --ep CM | --ratio R] [options] [import options]\n"
    "       wavanim bake DIR -o OUTDIR [same options] [--threads N]\n\n"
    "Compresses a clip (BVH, ASF/AMC, glTF, ACL sjson) into a wavelet clip asset; or every clip under DIR\n"
    "on all cores into OUTDIR (same relative paths, .wclip), with a summary table and OUTDIR/bake_report.json\n"
    "and .csv (per clip: input, frames, channels, animated_channels, sample_rate, raw_bytes, compressed_bytes,\n"
    "ratio, ep_cm, max_joint_error_cm, max_vv_error_cm, foot_contact_error_cm, bake_ms).\n"
    "Target (one of):\n"
    "  --max-error CM   max virtual-vertex error (default 0.01 cm; ACL clips: their error_threshold)\n"
    "  --ep CM          positional distortion e_p\n"
    "  --ratio R        compression ratio against frames x channels x 4 bytes\n"
    "Options:\n"
    "  --selection standard|optimized   one global tolerance, or then per-signal coarsening (default)\n"
    "  --effort default|fast  four coarsening passes, or one (about 10x quicker, a few % larger)\n"
    "  --shell CM        shell distance of the virtual vertices (default 3; ACL clips: their vertex_distance)\n"
    "  --levels N|race|auto  wavelet levels, at most 7; race: 0 to 3 searched side by side, the smallest\n"
    "                    after two coarsening passes finishing (default for --max-error; --ep / --ratio: 3);\n"
    "                    auto: full bakes at 0 to 4, keeping the smallest asset\n"
    "  --joint-error NAME=SCALE[,NAME=SCALE...]  per-joint (and subtree) error multipliers\n"
    "  --strip-skeleton  leave the skeleton section out (the engine binds by hash)\n"
    "  --coding resident|range|packed  the resident form, sampled where it lies (default; 0 levels), the\n"
    "                    range-coded file (smallest on disk; expanded on load) or the coefficient planes\n"
    "  --rotations vector|source|auto  joints with three Euler channels as rotation vectors (default),\n"
    "                    as their Euler angles, or both, keeping the smaller asset (auto: twice the bake time)\n"
    "  --foot-ik         store foot-correction signals, applied by two-bone IK at decode\n"
    "  --foot NAME[,NAME...]  the feet to correct (default: detected by name)\n"
    "  --foot-error CM   max error of the correction signals (default: the global tolerance)\n"
    "  --root-motion planar|full  split the root's motion into a root-motion track stored in the asset\n"
    "                    (planar: ground translation and heading; full: the whole root) and bake the\n"
    "                    clip in place (docs/runtime.md#root-motion)\n"
    "  --foot-markers    store foot-down sync markers (foot_down_l / foot_down_r) for sync groups\n"
    "  --events FILE.json  store these events and sync markers ({\"events\": [{\"time\": S, \"name\": N,\n"
    "                    \"kind\": \"event\"|\"sync\"}]}; docs/runtime.md#events)\n"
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
  const std::string effort = args.value("effort").value_or("default");
  if (effort == "fast") s.effort = Effort::kFast;
  else if (effort != "default") throw UsageError("--effort must be default or fast");
  const std::string selection = args.value("selection").value_or("optimized");
  if (selection == "standard") s.selection = Selection::kStandard;
  else if (selection != "optimized") throw UsageError("--selection must be standard or optimized");
  s.shell_cm = args.number("shell", 3.0);
  if (!args.value("shell") && !clip.source.acl_vertex_distance_cm.empty()) s.per_joint_shell_cm = clip.source.acl_vertex_distance_cm;
  if (args.value("levels") == std::optional<std::string>("auto")) {
    s.levels = kLevelsAuto;
  } else if (args.value("levels") == std::optional<std::string>("race")) {
    s.levels = kLevelsRace;
  } else if (args.value("levels")) {
    s.levels = static_cast<int>(args.number("levels", 0));
    if (s.levels < 0 || s.levels > 7) throw UsageError("--levels must be race, auto or in [0, 7]");
  }
  if (auto j = args.value("joint-error")) s.joint_error_scale = ParseJointErrors(*j);
  s.embed_skeleton = !args.flag("strip-skeleton");
  const std::string coding = args.value("coding").value_or("resident");
  if (coding == "packed") s.coding = ClipCoding::kPacked;
  else if (coding == "range") s.coding = ClipCoding::kRange;
  else if (coding != "resident") throw UsageError("--coding must be resident, range or packed");
  if (s.coding == ClipCoding::kResident && s.levels > 0)
    throw UsageError("--levels " + std::to_string(s.levels) + ": the resident form has no wavelet levels; give --coding range or packed with it");
  const std::string rotations = args.value("rotations").value_or("vector");
  if (rotations == "source") s.rotation_signals = RotationSignals::kSource;
  else if (rotations == "vector") s.rotation_signals = RotationSignals::kRotationVector;
  else if (rotations == "auto") s.rotation_signals = RotationSignals::kAuto;
  else throw UsageError("--rotations must be source, vector or auto");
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

AnnotationOptions AnnotationOptionsFrom(const Arguments& args, const ImportedClip& clip) {
  AnnotationOptions o;
  o.events = clip.events;  // the source's own (glTF animation extras)
  if (auto mode = args.value("root-motion")) o.root_motion = ParseRootMotionMode(*mode);
  o.foot_markers = args.flag("foot-markers");
  if (auto path = args.value("events")) {
    const std::vector<AnnotatedEvent> more = ReadEventsJson(*path);
    o.events.insert(o.events.end(), more.begin(), more.end());
  }
  return o;
}

std::string BakeReportJson(const ImportedClip& clip, const BakeSettings& settings, const AnnotatedBakeResult& a) {
  const BakeResult& r = a.result;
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
  j["coding"] = settings.coding == ClipCoding::kRange ? "range" : settings.coding == ClipCoding::kPacked ? "packed" : "resident";
  j["runtime_bytes"] = r.runtime_bytes;
  j["rotation_vector_joints"] = r.rotation_vector_joints;
  j["levels"] = r.levels;
  j["ratio"] = RawClipBytes(clip.clip) / static_cast<double>(r.bytes.size());
  j["target"] = settings.target == BakeTarget::kRatio ? "ratio" : settings.target == BakeTarget::kPositionalDistortion ? "ep_cm" : "max_vv_error_cm";
  j["target_value"] = settings.value;
  j["target_met"] = r.target_met;
  j["selection"] = settings.selection == Selection::kStandard ? "standard" : "optimized";
  j["ep_cm"] = r.error.positional_distortion_cm;
  j["max_joint_error_cm"] = r.error.max_joint_error_cm;
  j["max_vv_error_cm"] = r.error.max_virtual_vertex_error_cm;
  nlohmann::ordered_json lods = nlohmann::ordered_json::array();
  for (const BakeResult::LevelOfDetail& l : r.levels_of_detail)
    lods.push_back({{"ep_cm", l.ep_cm}, {"max_vv_error_cm", l.max_vv_error_cm}, {"bytes", l.bytes}});
  j["levels_of_detail"] = lods;
  j["tolerance_cm"] = r.tolerance_cm;
  j["evaluations"] = r.evaluations;
  j["bake_ms"] = r.bake_ms;
  j["foot_ik"] = !settings.foot_joints.empty();
  j["foot_contact_frames"] = r.foot_contact.contact_frames;
  j["foot_contact_error_cm"] = r.foot_contact.mean_error_cm;
  j["foot_contact_max_error_cm"] = r.foot_contact.max_error_cm;
  if (a.root_motion_bytes) {
    j["root_motion_bytes"] = a.root_motion_bytes;
    j["root_motion_max_vv_error_cm"] = a.root_motion_error.max_virtual_vertex_error_cm;
  }
  j["sync_markers"] = a.markers;
  j["events"] = a.events;
  return JsonText(j);
}

namespace {

struct DirRow {
  std::string input;
  std::string error;
  nlohmann::ordered_json report;
};

int BakeDirectory(const Arguments& args, const std::string& dir, const std::string& out_dir) {
  const std::vector<std::filesystem::path> inputs = FilesUnder(dir, IsClipFileName);
  if (inputs.empty()) throw UsageError("no clip files (.bvh, .amc, .gltf, .glb, .acl.sjson) under " + dir);
  const int threads = static_cast<int>(args.number("threads", std::max(1u, std::thread::hardware_concurrency())));
  if (threads < 1 || threads > 256) throw UsageError("--threads must be in [1, 256]");
  std::vector<DirRow> rows(inputs.size());
  OutputSet outputs;  // every asset that baked and the reports, committed together at the end
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  const bool terminal = isatty(fileno(stderr)) != 0;
  const bool quiet = args.flag("quiet");
  auto worker = [&]() {
    for (std::size_t i; (i = next++) < inputs.size();) {
      DirRow& row = rows[i];
      const std::filesystem::path rel = std::filesystem::relative(inputs[i], dir);
      row.input = rel.string();
      try {
        const ImportedClip clip = ImportClip(inputs[i].string(), ImportOptionsFrom(args));
        const BakeSettings settings = BakeSettingsFrom(args, clip);
        const AnnotatedBakeResult annotated = BakeAnnotatedClip(clip.clip, settings, AnnotationOptionsFrom(args, clip));
        const BakeResult& r = annotated.result;
        std::filesystem::path out = std::filesystem::path(out_dir) / rel;
        std::string stem = out.filename().string();
        if (stem.ends_with(".acl.sjson")) stem.resize(stem.size() - 10);
        else stem = out.stem().string();
        out.replace_filename(stem + ".wclip");
        std::filesystem::create_directories(out.parent_path());
        outputs.Add(out.string(), r.bytes);
        row.report = nlohmann::ordered_json::parse(BakeReportJson(clip, settings, annotated));
        row.report["input"] = row.input;
        if (!r.target_met) row.error = "target not met";
      } catch (const std::exception& e) {
        row.error = e.what();
      }
      const std::size_t k = ++done;
      if (quiet) continue;
      std::lock_guard<std::mutex> lock(print);
      if (terminal) {
        const int width = 30, filled = static_cast<int>(width * k / inputs.size());
        std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu %-40.40s", filled, "##############################", width - filled, "", k, inputs.size(), row.input.c_str());
        if (k == inputs.size()) std::fputc('\n', stderr);
      } else {
        std::fprintf(stderr, "[%zu/%zu] %s%s%s\n", k, inputs.size(), row.input.c_str(), row.error.empty() ? "" : ": ", row.error.c_str());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  // Summary, JSON and CSV.
  static const char* kColumns[] = {"input", "frames", "channels", "animated_channels", "sample_rate", "raw_bytes", "compressed_bytes", "ratio",
                                   "ep_cm", "max_joint_error_cm", "max_vv_error_cm", "foot_contact_error_cm", "bake_ms"};
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  std::string csv;
  for (const char* c : kColumns) csv += std::string(csv.empty() ? "" : ",") + c;
  csv += ",error\n";
  int failures = 0;
  double raw = 0, compressed = 0;
  std::printf("%-34s %7s %5s %10s %10s %8s %8s %8s %8s\n", "clip", "frames", "chan", "raw", "bytes", "ratio", "e_p cm", "vv cm", "ms");
  for (const DirRow& row : rows) {
    if (!row.error.empty() && row.report.is_null()) {
      ++failures;
      std::printf("%-34.34s  error: %s\n", row.input.c_str(), row.error.c_str());
      csv += row.input + std::string(12, ',') + ",\"" + row.error + "\"\n";
      all.push_back({{"input", row.input}, {"error", row.error}});
      continue;
    }
    if (!row.error.empty()) ++failures;
    const auto& j = row.report;
    raw += j["raw_bytes"].get<double>();
    compressed += j["compressed_bytes"].get<double>();
    std::printf("%-34.34s %7d %5d %10.0f %10zu %8.2f %8.4f %8.4f %8.0f%s\n", row.input.c_str(), j["frames"].get<int>(), j["channels"].get<int>(),
                j["raw_bytes"].get<double>(), j["compressed_bytes"].get<std::size_t>(), j["ratio"].get<double>(), j["ep_cm"].get<double>(),
                j["max_vv_error_cm"].get<double>(), j["bake_ms"].get<double>(), row.error.empty() ? "" : "  (target not met)");
    std::string line;
    for (const char* c : kColumns) {
      if (!line.empty()) line += ",";
      line += j[c].is_string() ? j[c].get<std::string>() : j[c].dump();
    }
    csv += line + "," + row.error + "\n";
    all.push_back(j);
  }
  std::printf("%zu clips, %d failed; total %.0f -> %.0f bytes, ratio %.2f\n", rows.size(), failures, raw, compressed, compressed > 0 ? raw / compressed : 0.0);
  std::filesystem::create_directories(out_dir);
  outputs.Add((std::filesystem::path(out_dir) / "bake_report.json").string(), JsonText(all) + "\n");
  outputs.Add((std::filesystem::path(out_dir) / "bake_report.csv").string(), csv);
  outputs.Commit();
  return failures ? 1 : 0;
}

}  // namespace

int Bake(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  for (const char* v : {"output", "max-error", "ep", "ratio", "selection", "effort", "shell", "levels", "joint-error", "report", "foot", "foot-error", "threads", "coding", "rotations", "root-motion", "events"}) valued.insert(v);
  const Arguments args(argv, valued, {"strip-skeleton", "quiet", "foot-ik", "foot-markers"});
  if (args.help()) {
    std::printf("%s\n%s", kBakeHelp, kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected one input clip or folder");
  const auto output = args.value("output");
  if (!output) throw UsageError("-o OUT is required");
  if (std::filesystem::is_directory(args.positional()[0])) return BakeDirectory(args, args.positional()[0], *output);
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  const BakeSettings settings = BakeSettingsFrom(args, clip);
  const AnnotatedBakeResult annotated = BakeAnnotatedClip(clip.clip, settings, AnnotationOptionsFrom(args, clip));
  const BakeResult& result = annotated.result;
  const std::string report = BakeReportJson(clip, settings, annotated);
  OutputSet outputs;  // the asset and its report, or neither
  outputs.Add(*output, result.bytes);
  if (auto path = args.value("report")) outputs.Add(*path, report + "\n");
  outputs.Commit();
  if (!args.flag("quiet")) std::printf("%s\n", report.c_str());
  if (!result.target_met) {
    std::fprintf(stderr, "wavanim bake: %s: the target was not met (best result written)\n", clip.source.path.c_str());
    return 1;
  }
  return 0;
}

}  // namespace wavanim::cli

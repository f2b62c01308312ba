// `wavanim export` (a .wclip back to BVH / glTF) and `wavanim eval` (the
// metrics of a .wclip against its original).
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"

namespace wavanim::cli {

int Export(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert("output");
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf("usage: wavanim export IN.wclip -o OUT.bvh|OUT.glb|OUT.gltf [--skeleton-from FILE] [import options]\n\n"
                "Decodes a whole wavelet clip (foot corrections applied) and writes it: BVH with the source's hierarchy,\n"
                "channel order and length unit, so it compares line by line with the original file.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected one .wclip file");
  const auto output = args.value("output");
  if (!output) throw UsageError("-o OUT is required");
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  for (const std::string& w : ExportClip(clip, *output)) std::fprintf(stderr, "wavanim export: warning: %s\n", w.c_str());
  return 0;
}

int Eval(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert("shell");
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf("usage: wavanim eval ORIGINAL IN.wclip [--shell CM] [import options]\n\n"
                "The metrics of a wavelet clip against its original, as JSON: sizes and ratio, e_p, max joint error,\n"
                "max virtual-vertex error (shell --shell, default 3 cm) and footskate on contact frames (cm).\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 2) throw UsageError("expected ORIGINAL and IN.wclip");
  const ImportOptions options = ImportOptionsFrom(args);
  const ImportedClip original = ImportClip(args.positional()[0], options);
  const ImportedClip decoded = ImportClip(args.positional()[1], options);
  ErrorMetricsOptions metric_options;
  metric_options.shell_distance_cm = args.number("shell", 3.0);
  if (!args.value("shell") && !original.source.acl_vertex_distance_cm.empty()) metric_options.per_joint_shell_cm = original.source.acl_vertex_distance_cm;
  const ErrorReport r = MeasureError(original.clip, decoded.clip, metric_options);
  const FootContactReport feet = MeasureFootContact(original.clip, decoded.clip, DetectFeet(*original.clip.skeleton));
  const double bytes = static_cast<double>(std::filesystem::file_size(args.positional()[1]));
  nlohmann::ordered_json j;
  j["original"] = original.source.path;
  j["clip"] = decoded.source.path;
  j["frames"] = r.frames;
  j["channels"] = original.clip.channel_count();
  j["raw_bytes"] = RawClipBytes(original.clip);
  j["compressed_bytes"] = bytes;
  j["ratio"] = RawClipBytes(original.clip) / bytes;
  j["ep_cm"] = r.positional_distortion_cm;
  j["max_joint_error_cm"] = r.max_joint_error_cm;
  j["max_vv_error_cm"] = r.max_virtual_vertex_error_cm;
  j["shell_distance_cm"] = metric_options.shell_distance_cm;
  j["foot_contact_frames"] = feet.contact_frames;
  j["foot_contact_error_cm"] = feet.mean_error_cm;
  j["foot_contact_max_error_cm"] = feet.max_error_cm;
  std::printf("%s\n", JsonText(j).c_str());
  return 0;
}

}  // namespace wavanim::cli

#include <cstdio>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"

namespace wavanim::cli {

int Compare(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert("shell");
  const Arguments args(argv, valued, {"per-joint"});
  if (args.help()) {
    std::printf("usage: wavanim compare ORIGINAL OTHER [--shell CM] [--per-joint] [import options]\n\n"
                "Prints, as JSON, the error of OTHER against ORIGINAL (same joints and frame count):\n"
                "positional distortion e_p, max joint error and max virtual-vertex error (shell distance\n"
                "--shell, default 3 cm), in centimetres (docs/metrics.md). --per-joint adds per-joint maxima.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 2) throw UsageError("expected ORIGINAL and OTHER");
  const ImportOptions options = ImportOptionsFrom(args);
  const ImportedClip a = ImportClip(args.positional()[0], options);
  const ImportedClip b = ImportClip(args.positional()[1], options);
  ErrorMetricsOptions metric_options;
  metric_options.shell_distance_cm = args.number("shell", 3.0);
  const ErrorReport r = MeasureError(a.clip, b.clip, metric_options);
  const Skeleton& s = *a.clip.skeleton;
  nlohmann::ordered_json j;
  j["frames"] = r.frames;
  j["joints"] = r.joints;
  j["positional_distortion_cm"] = r.positional_distortion_cm;
  j["max_joint_error_cm"] = r.max_joint_error_cm;
  j["max_joint_error_at"] = {{"joint", s.joints[r.max_joint_error_joint].name}, {"frame", r.max_joint_error_frame}};
  j["max_virtual_vertex_error_cm"] = r.max_virtual_vertex_error_cm;
  j["max_virtual_vertex_error_at"] = {{"joint", s.joints[r.max_virtual_vertex_error_joint].name},
                                      {"frame", r.max_virtual_vertex_error_frame}};
  j["shell_distance_cm"] = metric_options.shell_distance_cm;
  if (args.flag("per-joint")) {
    for (int k = 0; k < r.joints; ++k)
      j["per_joint"][s.joints[k].name] = {{"max_joint_error_cm", r.per_joint_max_joint_error_cm[k]},
                                          {"max_virtual_vertex_error_cm", r.per_joint_max_virtual_vertex_error_cm[k]}};
  }
  std::printf("%s\n", JsonText(j).c_str());
  return 0;
}

}  // namespace wavanim::cli

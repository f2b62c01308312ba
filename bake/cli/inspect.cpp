#include <cstdio>

#include "arguments.h"
#include "commands.h"
#include "wavanim/bake/clip_summary.h"
#include "wavanim/bake/import/import.h"

namespace wavanim::cli {

int Inspect(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf("usage: wavanim inspect FILE [import options]\n\n"
                "Prints a JSON summary of FILE (.bvh, .amc, .asf, .gltf, .glb, .sjson): format, joints, frames,\n"
                "sample rate, duration, channels, animated channels and the length unit with the reason for it.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one FILE");
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  std::printf("%s\n", ClipSummaryJson(clip).c_str());
  return 0;
}

}  // namespace wavanim::cli

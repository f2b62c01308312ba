#include <cstdio>

#include "arguments.h"
#include "commands.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/bake/import/import.h"

namespace wavanim::cli {

int Convert(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"output", "out-unit"});
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf("usage: wavanim convert IN -o OUT [--out-unit U] [import options]\n\n"
                "Converts IN (.bvh, .amc, .asf, .gltf, .glb, .sjson) to OUT (.bvh, .glb, .gltf).\n"
                "BVH output keeps a BVH source's hierarchy, channel order and unit; --out-unit overrides the unit.\n"
                "glTF output from a glTF source keeps its meshes and skins and replaces the animations.\n"
                "OUT is written to a temporary file and renamed: a failed conversion leaves nothing behind.\n\n%s",
                kImportOptionsHelp);
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one input file");
  const auto output = args.value("output");
  if (!output) throw UsageError("missing -o OUT");
  ExportOptions export_options;
  if (const auto unit = args.value("out-unit")) {
    const auto parsed = ParseLengthUnit(*unit);
    if (!parsed) throw UsageError("--out-unit: unknown unit '" + *unit + "'");
    export_options.bvh_unit_in_metres = parsed->first;
  }
  const ImportedClip clip = ImportClip(args.positional()[0], ImportOptionsFrom(args));
  for (const std::string& w : ExportClip(clip, *output, export_options)) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return 0;
}

}  // namespace wavanim::cli

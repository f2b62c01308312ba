#include "wavanim/bake/export/export.h"

#include <algorithm>
#include <filesystem>

#include "wavanim/base/error.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/export/gltf.h"

namespace wavanim {

std::vector<std::string> ExportClip(const ImportedClip& clip, const std::string& path, const ExportOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::vector<std::string> warnings;
  if (ext == ".bvh") {
    BvhExportOptions bvh;
    bvh.unit_in_metres = options.bvh_unit_in_metres;
    ExportBvhFile(clip, path, bvh, &warnings);
  } else if (ext == ".glb" || ext == ".gltf") {
    ExportGltfFile(clip, path, &warnings);
  } else {
    throw UsageError("cannot export to '" + path + "': unknown extension (use .bvh, .glb or .gltf)");
  }
  return warnings;
}

}  // namespace wavanim

// Export to a file chosen by extension: .bvh, .glb (binary glTF) or .gltf
// (glTF with embedded buffers). Written atomically (temporary file + rename).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

struct ExportOptions {
  std::optional<double> bvh_unit_in_metres;  // BVH: default the source's unit
};

// Returns warnings (e.g. data the format cannot hold); throws wavanim::Error.
std::vector<std::string> ExportClip(const ImportedClip& clip, const std::string& path, const ExportOptions& options = {});

}  // namespace wavanim

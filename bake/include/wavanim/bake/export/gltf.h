// glTF 2.0 writer (.glb binary, or .gltf with embedded buffers). Joints become
// nodes with their rest TRS; one animation with LINEAR translation / rotation
// (/ scale) channels at the clip's sample times. A clip imported from glTF is
// written onto a copy of its source document (meshes, skins, materials and
// images kept, the old animations replaced), so it plays on the original mesh.
#pragma once

#include <string>
#include <vector>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

// Returns the file bytes.
std::string ExportGltf(const ImportedClip& clip, bool binary, std::vector<std::string>* warnings = nullptr);
// Binary when the path ends in .glb.
void ExportGltfFile(const ImportedClip& clip, const std::string& path, std::vector<std::string>* warnings = nullptr);

}  // namespace wavanim

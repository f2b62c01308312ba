// Import any supported file, chosen by extension: .bvh, .amc (with its .asf),
// .asf (skeleton only: one rest frame), .gltf/.glb, .sjson (ACL clip), .wclip
// (a baked wavelet clip, decoded), .fbx and .dae (through Assimp).
#pragma once

#include <string>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

ImportedClip ImportClip(const std::string& path, const ImportOptions& options = {});

}  // namespace wavanim

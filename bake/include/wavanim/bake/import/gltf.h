// glTF 2.0 (.gltf, .glb) reader through tinygltf. The skeleton is every skin
// joint and every animated node, plus all their ancestors, in depth-first
// order; one animation (ImportOptions::gltf_animation) is resampled at a
// uniform rate (default: the densest key rate) with the sampler's own
// interpolation (LINEAR: lerp / slerp, STEP, CUBICSPLINE: Hermite).
// Rotations stay quaternion tracks, made hemisphere-continuous.
#pragma once

#include <string>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

ImportedClip ImportGltfFile(const std::string& path, const ImportOptions& options = {});
// `binary`: GLB container, else JSON. `base_dir` resolves external buffer URIs.
ImportedClip ImportGltf(const std::string& bytes, const std::string& file_name, bool binary,
                        const ImportOptions& options = {}, const std::string& base_dir = "");

}  // namespace wavanim

// The parsed source glTF, kept with an imported clip so that exporting it back
// can keep its meshes, skins and materials (bake-internal).
#pragma once

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

struct GltfDocument {
  tinygltf::Model model;
  bool binary = false;
};

// Loads .gltf / .glb bytes with images left undecoded; throws ImportError.
// External buffers are read only under options.gltf_file_root (default:
// base_dir), within options.limits.
std::shared_ptr<GltfDocument> LoadGltfDocument(const std::string& bytes, const std::string& file_name,
                                               const std::string& base_dir, bool binary, const ImportOptions& options);

}  // namespace wavanim

#include "wavanim/bake/import/import.h"

#include <algorithm>
#include <filesystem>

#include "wavanim/base/error.h"
#include "wavanim/bake/folder_walk.h"
#include "wavanim/bake/import/acl_sjson.h"
#include "wavanim/bake/import/asf_amc.h"
#ifdef WAVANIM_HAVE_ASSIMP
#include "wavanim/bake/import/assimp_scene.h"
#endif
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/import/gltf.h"
#include "wavanim/bake/import/wclip.h"

namespace wavanim {

ImportedClip ImportClip(const std::string& path, const ImportOptions& options) {
  const std::string ext = LowerExtension(path);
  if (ext == ".bvh") return ImportBvhFile(path, options);
  if (ext == ".amc") return ImportAmcFile(path, options);
  if (ext == ".asf") return ImportAsfFile(path, options);
  if (ext == ".sjson") return ImportAclSjsonFile(path, options);
  if (ext == ".gltf" || ext == ".glb") return ImportGltfFile(path, options);
  if (ext == ".wclip") return ImportWclipFile(path, options);
#ifdef WAVANIM_HAVE_ASSIMP
  if (ext == ".fbx" || ext == ".dae") return ImportAssimpFile(path, options);
#else
  if (ext == ".fbx" || ext == ".dae") throw ImportError(path, "", "FBX and Collada are read through Assimp, which this build (WebAssembly) does not have: convert with `wavanim convert` first");
#endif
  throw ImportError(path, "", "unknown file type '" + ext + "' (expected .bvh, .amc, .asf, .gltf, .glb, .sjson, .wclip, .fbx or .dae)");
}

}  // namespace wavanim

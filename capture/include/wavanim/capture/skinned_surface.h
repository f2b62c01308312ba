// The surface of a skinned glTF character (bake's ReadGltfSkinnedMeshes),
// posed by a clip on its skeleton: linear-blend skinning of the vertices,
// then random points on the triangles by area, coloured by the material's
// base colour texture. The synthetic captures' alternative to the capsule
// body (cloud_synthesis.h), for clips retargeted onto the character.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "wavanim/bake/import/gltf_mesh.h"
#include "wavanim/capture/cloud_synthesis.h"
#include "wavanim/capture/image_codec.h"

namespace wavanim::capture {

class SkinnedSurface {
 public:
  // Decodes each mesh's texture (PNG or JPEG, up to 2^26 pixels); throws
  // ImportError naming `file` for a texture that does not decode.
  SkinnedSurface(std::vector<SkinnedMesh> meshes, const std::string& file);

  // `count` candidates on the skinned surface at the pose `model` (model
  // matrices of the clip's skeleton). Deterministic for seed and frame.
  std::vector<SurfacePoint> Sample(std::span<const glm::dmat4> model, int count, std::uint64_t seed, std::uint64_t frame_index) const;

 private:
  std::vector<SkinnedMesh> meshes_;
  std::vector<RgbImage> textures_;  // per mesh; empty without one
};

}  // namespace wavanim::capture

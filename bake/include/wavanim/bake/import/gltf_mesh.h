// The skinned meshes of an imported glTF clip, for tools that need the
// character's surface (capture/'s synthetic point clouds): every primitive
// of every node with a skin, as triangles with positions, normals, texture
// coordinates, up to four joint influences (skeleton joint indices of the
// imported clip) and the skin's inverse bind matrices, plus the base colour
// of its material (factor and the encoded texture image, not decoded).
// Accessors are read with the importer's bounds checks.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

struct SkinnedMesh {
  std::vector<glm::vec3> positions, normals;  // bind pose, mesh space; normals empty when the file has none
  std::vector<glm::vec2> uvs;                 // TEXCOORD_0, or empty
  std::vector<std::array<std::int32_t, 4>> joints;  // skeleton joints of the clip
  std::vector<glm::vec4> weights;                   // summing to 1
  std::vector<std::uint32_t> triangles;             // 3 vertex indices each
  std::vector<glm::mat4> inverse_bind;              // per skeleton joint (identity for joints outside the skin)
  glm::vec4 base_colour{1.0f};                      // the material's baseColorFactor
  std::string texture;                              // the base colour texture's encoded image, or empty
  std::string texture_mime;                         // "image/png", "image/jpeg", ...
};

// Throws ImportError when the clip was not imported from glTF, has no skinned
// mesh, or an accessor, index or joint is out of range.
std::vector<SkinnedMesh> ReadGltfSkinnedMeshes(const ImportedClip& clip);

}  // namespace wavanim

// FBX (binary and ASCII) and Collada (.dae) through Assimp
// (docs/formats.md#fbx): the skeleton from the node hierarchy (the bones of
// the meshes' skins, the animated nodes and their ancestors), one animation
// (take) as the clip, in metres and Y up.
#pragma once

#include <string>
#include <vector>

#include "wavanim/bake/import/gltf_mesh.h"
#include "wavanim/bake/imported_clip.h"

namespace wavanim {

// `format_hint` is the file's extension without the dot, lower case ("fbx", "dae").
// ImportOptions::gltf_animation names the take (name or index; empty: the
// first). Throws ImportError naming the file for what Assimp cannot read and
// for what it read but wavanim cannot use (no animation and no skin, key
// times that decrease, values that are not finite, too many joints or frames).
ImportedClip ImportAssimpScene(const std::string& bytes, const std::string& file, const std::string& format_hint,
                               const ImportOptions& options = {});
ImportedClip ImportAssimpFile(const std::string& path, const ImportOptions& options = {});

// The skinned meshes of a clip imported from FBX or Collada (read from its
// file again), in the SkinnedMesh convention of gltf_mesh.h: bind-pose
// positions in the clip's model space (metres, Y up), the four largest
// influences per vertex (renormalised; a vertex no bone weights follows
// joint 0), per joint the inverse bind matrix, so that a vertex is
// sum_k w_k * model(joint_k) * inverse_bind(joint_k) * position. No normals,
// texture coordinates or materials yet. Throws ImportError for a clip from
// another format, a file with no skinned mesh, or a bone that is no joint.
std::vector<SkinnedMesh> ReadAssimpSkinnedMeshes(const ImportedClip& clip, const ImportOptions& options = {});

// The names of the file's animations (takes), in file order ("" for an unnamed one).
std::vector<std::string> AssimpAnimationNames(const std::string& path, const ImportOptions& options = {});

}  // namespace wavanim

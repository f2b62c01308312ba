#include "wavanim/bake/import/gltf_mesh.h"

#include <glm/gtc/type_ptr.hpp>

#include "gltf_accessor.h"
#include "gltf_document.h"

namespace wavanim {

std::vector<SkinnedMesh> ReadGltfSkinnedMeshes(const ImportedClip& clip) {
  const std::string& file = clip.source.path;
  if (clip.source.format != SourceFormat::kGltf || !clip.source.gltf) throw ImportError(file, "", "not a glTF clip: no mesh to read");
  const tinygltf::Model& model = clip.source.gltf->model;
  const AccessorReader reader(model, file);
  std::vector<int> joint_of_node(model.nodes.size(), -1);
  for (std::size_t j = 0; j < clip.source.gltf_nodes.size(); ++j) joint_of_node[static_cast<std::size_t>(clip.source.gltf_nodes[j])] = static_cast<int>(j);
  const int joints = clip.clip.skeleton->joint_count();
  std::vector<SkinnedMesh> meshes;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.mesh < 0 || node.skin < 0) continue;
    const std::string where = "nodes[" + std::to_string(n) + "]";
    if (node.mesh >= static_cast<int>(model.meshes.size())) reader.Fail(where + ".mesh", "index out of range");
    if (node.skin >= static_cast<int>(model.skins.size())) reader.Fail(where + ".skin", "index out of range");
    const tinygltf::Skin& skin = model.skins[static_cast<std::size_t>(node.skin)];
    const std::string skin_path = "skins[" + std::to_string(node.skin) + "]";
    std::vector<int> skeleton_joint(skin.joints.size());
    for (std::size_t k = 0; k < skin.joints.size(); ++k) {
      const int sj = skin.joints[k];
      if (sj < 0 || sj >= static_cast<int>(model.nodes.size()) || joint_of_node[static_cast<std::size_t>(sj)] < 0)
        reader.Fail(skin_path + ".joints[" + std::to_string(k) + "]", "not a joint of the imported skeleton");
      skeleton_joint[k] = joint_of_node[static_cast<std::size_t>(sj)];
    }
    std::vector<float> ibm;
    if (skin.inverseBindMatrices >= 0) {
      ibm = reader.Read(skin.inverseBindMatrices, 16, skin_path + ".inverseBindMatrices");
      if (ibm.size() != 16 * skin.joints.size()) reader.Fail(skin_path + ".inverseBindMatrices", "not one matrix per joint");
    }
    const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      const std::string path = "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) + "]";
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;  // points and lines have no surface
      auto attribute = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      if (attribute("POSITION") < 0 || attribute("JOINTS_0") < 0 || attribute("WEIGHTS_0") < 0) continue;
      SkinnedMesh m;
      m.inverse_bind.assign(static_cast<std::size_t>(joints), glm::mat4(1.0f));
      for (std::size_t k = 0; k < skin.joints.size() && !ibm.empty(); ++k)
        m.inverse_bind[static_cast<std::size_t>(skeleton_joint[k])] = glm::make_mat4(ibm.data() + 16 * k);
      const std::vector<float> pos = reader.Read(attribute("POSITION"), 3, path + ".POSITION");
      const std::size_t vertices = pos.size() / 3;
      for (std::size_t v = 0; v < vertices; ++v) m.positions.emplace_back(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
      if (attribute("NORMAL") >= 0) {
        const std::vector<float> nrm = reader.Read(attribute("NORMAL"), 3, path + ".NORMAL");
        if (nrm.size() != pos.size()) reader.Fail(path + ".NORMAL", "not one per vertex");
        for (std::size_t v = 0; v < vertices; ++v) m.normals.emplace_back(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]);
      }
      if (attribute("TEXCOORD_0") >= 0) {
        const std::vector<float> uv = reader.Read(attribute("TEXCOORD_0"), 2, path + ".TEXCOORD_0");
        if (uv.size() != 2 * vertices) reader.Fail(path + ".TEXCOORD_0", "not one per vertex");
        for (std::size_t v = 0; v < vertices; ++v) m.uvs.emplace_back(uv[2 * v], uv[2 * v + 1]);
      }
      const std::vector<std::uint32_t> influence = reader.ReadIntegers(attribute("JOINTS_0"), 4, static_cast<std::uint32_t>(skin.joints.size()), path + ".JOINTS_0");
      const std::vector<float> weight = reader.Read(attribute("WEIGHTS_0"), 4, path + ".WEIGHTS_0");
      if (influence.size() != 4 * vertices || weight.size() != 4 * vertices) reader.Fail(path, "JOINTS_0 / WEIGHTS_0 not one per vertex");
      for (std::size_t v = 0; v < vertices; ++v) {
        std::array<std::int32_t, 4> j;
        glm::vec4 w(weight[4 * v], weight[4 * v + 1], weight[4 * v + 2], weight[4 * v + 3]);
        for (int k = 0; k < 4; ++k) j[static_cast<std::size_t>(k)] = skeleton_joint[influence[4 * v + static_cast<std::size_t>(k)]];
        const float sum = w.x + w.y + w.z + w.w;
        if (!(sum > 0.0f)) reader.Fail(path + ".WEIGHTS_0", "vertex " + std::to_string(v) + " has no weight");
        m.joints.push_back(j);
        m.weights.push_back(w / sum);
      }
      if (prim.indices >= 0) {
        m.triangles = reader.ReadIntegers(prim.indices, 1, static_cast<std::uint32_t>(vertices), path + ".indices");
      } else {
        for (std::size_t v = 0; v < vertices; ++v) m.triangles.push_back(static_cast<std::uint32_t>(v));
      }
      m.triangles.resize(m.triangles.size() / 3 * 3);
      if (prim.material >= 0 && prim.material < static_cast<int>(model.materials.size())) {
        const auto& pbr = model.materials[static_cast<std::size_t>(prim.material)].pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() == 4)
          m.base_colour = glm::vec4(static_cast<float>(pbr.baseColorFactor[0]), static_cast<float>(pbr.baseColorFactor[1]),
                                    static_cast<float>(pbr.baseColorFactor[2]), static_cast<float>(pbr.baseColorFactor[3]));
        const int t = pbr.baseColorTexture.index;
        if (t >= 0 && t < static_cast<int>(model.textures.size())) {
          const int source = model.textures[static_cast<std::size_t>(t)].source;
          if (source >= 0 && source < static_cast<int>(model.images.size())) {
            const tinygltf::Image& image = model.images[static_cast<std::size_t>(source)];
            m.texture_mime = image.mimeType;
            if (!image.image.empty()) {
              m.texture.assign(image.image.begin(), image.image.end());
            } else if (image.bufferView >= 0 && image.bufferView < static_cast<int>(model.bufferViews.size())) {
              const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(image.bufferView)];
              if (view.buffer >= 0 && view.buffer < static_cast<int>(model.buffers.size()) &&
                  static_cast<std::uint64_t>(view.byteOffset) + view.byteLength <= model.buffers[static_cast<std::size_t>(view.buffer)].data.size()) {
                const auto& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
                m.texture.assign(data.begin() + static_cast<std::ptrdiff_t>(view.byteOffset), data.begin() + static_cast<std::ptrdiff_t>(view.byteOffset + view.byteLength));
              }
            }
          }
        }
      }
      meshes.push_back(std::move(m));
    }
  }
  if (meshes.empty()) throw ImportError(file, "", "no skinned triangle mesh (a node with a mesh and a skin, POSITION, JOINTS_0, WEIGHTS_0)");
  return meshes;
}

}  // namespace wavanim

#include "assimp_snapshot.h"

#include <cerrno>
#include <cstring>
#include <string_view>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wavanim/base/error.h"

namespace wavanim {

std::optional<double> AssimpSnapshot::Number(const std::string& key) const {
  for (const auto& [k, v] : numbers)
    if (k == key) return v;
  return std::nullopt;
}

namespace {

// The snapshot's wire form between the child and the parent: a status byte
// (0 scene, 1 error message), then length-prefixed fields. The parent checks
// every length against what is left.
class Writer {
 public:
  void Byte(unsigned char b) { out.push_back(static_cast<char>(b)); }
  void Size(std::uint64_t n) { out.append(reinterpret_cast<const char*>(&n), sizeof n); }
  void Real(double d) { out.append(reinterpret_cast<const char*>(&d), sizeof d); }
  void Text(std::string_view s) {
    Size(s.size());
    out.append(s);
  }
  std::string out;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}
  unsigned char Byte() { return static_cast<unsigned char>(Take(1)[0]); }
  std::uint64_t Size(std::uint64_t most) {
    std::uint64_t n;
    std::memcpy(&n, Take(sizeof n).data(), sizeof n);
    if (n > most) Fail();
    return n;
  }
  double Real() {
    double d;
    std::memcpy(&d, Take(sizeof d).data(), sizeof d);
    return d;
  }
  std::string Text() { return std::string(Take(Size(bytes_.size()))); }
  std::uint64_t left() const { return bytes_.size(); }

 private:
  std::string_view Take(std::uint64_t n) {
    if (n > bytes_.size()) Fail();
    const std::string_view part = bytes_.substr(0, n);
    bytes_.remove_prefix(n);
    return part;
  }
  [[noreturn]] void Fail() const { throw ImportError(file_, "", "the Assimp reader process returned a damaged scene"); }
  std::string_view bytes_;
  const std::string& file_;
};

// The mesh Assimp makes up for a scene without one (its SkeletonMeshBuilder:
// a bone on every node), which says nothing about which nodes are bones.
bool IsAssimpSkeletonMesh(const aiScene& scene, const aiMesh& mesh) {
  if (!(scene.mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene.mMaterials || mesh.mMaterialIndex >= scene.mNumMaterials) return false;
  aiString name;
  return scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS && std::string_view(name.C_Str()) == "SkeletonMaterial";
}

template <typename Key, typename Put>
void WriteKeys(Writer& w, const Key* keys, unsigned n, Put put) {
  w.Size(keys ? n : 0);
  for (unsigned k = 0; keys && k < n; ++k) {
    w.Real(keys[k].mTime);
    put(keys[k].mValue);
  }
}

// In the child: the scene as the wire form, or the reason there is none.
std::string Snapshot(const std::string& bytes, const std::string& hint, const InputLimits& limits) {
  Writer w;
  Assimp::Importer importer;
  // FBX pivots, pre- and post-rotations kept as Assimp's "$AssimpFbx$" helper
  // nodes, which the import folds into the joint they belong to (asked to
  // fold them itself, Assimp 5.2 drops the helper nodes but keeps their
  // animation channels); animations read, nothing else processed.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, hint.c_str());
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    w.Byte(1);
    w.Text("Assimp cannot read it: " + ElideForMessage(why.empty() ? "not a valid file" : why, 200));
    return w.out;
  }
  // Nodes, depth-first (an explicit stack: a deep hierarchy must not overflow).
  std::vector<std::pair<const aiNode*, int>> stack = {{scene->mRootNode, -1}};
  Writer nodes;
  std::uint64_t count = 0;
  std::vector<int> node_of_mesh(scene->mMeshes ? scene->mNumMeshes : 0, -1);
  while (!stack.empty()) {
    const auto [n, p] = stack.back();
    stack.pop_back();
    if (++count > static_cast<std::uint64_t>(limits.max_joints)) {
      w.Byte(1);
      w.Text("more than " + std::to_string(limits.max_joints) + " nodes (--max-joints)");
      return w.out;
    }
    nodes.Text(n->mName.C_Str());
    nodes.Size(static_cast<std::uint64_t>(p + 1));
    const ai_real* m = &n->mTransformation.a1;
    for (int i = 0; i < 16; ++i) nodes.Real(m[i]);
    const int index = static_cast<int>(count - 1);
    for (unsigned i = 0; n->mMeshes && i < n->mNumMeshes; ++i)
      if (n->mMeshes[i] < node_of_mesh.size() && node_of_mesh[n->mMeshes[i]] < 0) node_of_mesh[n->mMeshes[i]] = index;
    for (unsigned c = n->mChildren ? n->mNumChildren : 0; c-- > 0;)
      if (n->mChildren[c]) stack.push_back({n->mChildren[c], index});
  }
  w.Byte(0);
  w.Size(count);
  w.out += nodes.out;
  std::vector<std::string> bones;
  for (unsigned i = 0; scene->mMeshes && i < scene->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[i];
    if (!mesh || !mesh->mBones || IsAssimpSkeletonMesh(*scene, *mesh)) continue;
    for (unsigned b = 0; b < mesh->mNumBones; ++b)
      if (mesh->mBones[b]) bones.emplace_back(mesh->mBones[b]->mName.C_Str());
  }
  w.Size(bones.size());
  for (const std::string& b : bones) w.Text(b);
  std::vector<std::string> not_bones;
  for (unsigned i = 0; scene->mCameras && i < scene->mNumCameras; ++i)
    if (scene->mCameras[i]) not_bones.emplace_back(scene->mCameras[i]->mName.C_Str());
  for (unsigned i = 0; scene->mLights && i < scene->mNumLights; ++i)
    if (scene->mLights[i]) not_bones.emplace_back(scene->mLights[i]->mName.C_Str());
  w.Size(not_bones.size());
  for (const std::string& b : not_bones) w.Text(b);
  const unsigned animations = scene->mAnimations ? scene->mNumAnimations : 0;
  w.Size(animations);
  for (unsigned a = 0; a < animations; ++a) {
    const aiAnimation* anim = scene->mAnimations[a];
    w.Text(anim ? anim->mName.C_Str() : "");
    w.Real(anim ? anim->mTicksPerSecond : 0.0);
    const unsigned channels = anim && anim->mChannels ? anim->mNumChannels : 0;
    w.Size(channels);
    for (unsigned c = 0; c < channels; ++c) {
      const aiNodeAnim* ch = anim->mChannels[c];
      w.Text(ch ? ch->mNodeName.C_Str() : "");
      auto vector = [&](const aiVector3D& v) { w.Real(v.x), w.Real(v.y), w.Real(v.z), w.Real(0.0); };
      auto quaternion = [&](const aiQuaternion& q) { w.Real(q.x), w.Real(q.y), w.Real(q.z), w.Real(q.w); };
      WriteKeys(w, ch ? ch->mPositionKeys : nullptr, ch ? ch->mNumPositionKeys : 0, vector);
      WriteKeys(w, ch ? ch->mRotationKeys : nullptr, ch ? ch->mNumRotationKeys : 0, quaternion);
      WriteKeys(w, ch ? ch->mScalingKeys : nullptr, ch ? ch->mNumScalingKeys : 0, vector);
    }
  }
  std::vector<std::pair<std::string, double>> numbers;
  for (unsigned i = 0; scene->mMetaData && i < scene->mMetaData->mNumProperties; ++i) {
    const aiMetadataEntry& e = scene->mMetaData->mValues[i];
    if (!e.mData) continue;
    double v;
    switch (e.mType) {
      case AI_BOOL: v = *static_cast<const bool*>(e.mData) ? 1.0 : 0.0; break;
      case AI_INT32: v = *static_cast<const std::int32_t*>(e.mData); break;
      case AI_UINT64: v = static_cast<double>(*static_cast<const std::uint64_t*>(e.mData)); break;
      case AI_FLOAT: v = *static_cast<const float*>(e.mData); break;
      case AI_DOUBLE: v = *static_cast<const double*>(e.mData); break;
      default: continue;
    }
    numbers.emplace_back(scene->mMetaData->mKeys[i].C_Str(), v);
  }
  w.Size(numbers.size());
  for (const auto& [k, v] : numbers) w.Text(k), w.Real(v);
  // The skinned meshes: positions, triangles, bones with their offsets and weights.
  std::vector<unsigned> skinned;
  for (unsigned i = 0; scene->mMeshes && i < scene->mNumMeshes; ++i)
    if (scene->mMeshes[i] && scene->mMeshes[i]->mBones && scene->mMeshes[i]->mNumBones && scene->mMeshes[i]->mVertices &&
        !IsAssimpSkeletonMesh(*scene, *scene->mMeshes[i]) && node_of_mesh[i] >= 0)
      skinned.push_back(i);
  w.Size(skinned.size());
  for (const unsigned i : skinned) {
    const aiMesh& mesh = *scene->mMeshes[i];
    w.Size(static_cast<std::uint64_t>(node_of_mesh[i]));
    w.Size(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) w.Real(mesh.mVertices[v].x), w.Real(mesh.mVertices[v].y), w.Real(mesh.mVertices[v].z);
    std::vector<std::uint32_t> triangles;
    for (unsigned f = 0; mesh.mFaces && f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      for (unsigned k = 2; face.mIndices && k < face.mNumIndices; ++k)
        triangles.insert(triangles.end(), {face.mIndices[0], face.mIndices[k - 1], face.mIndices[k]});
    }
    w.Size(triangles.size());
    for (const std::uint32_t t : triangles) w.Size(t);
    w.Size(mesh.mNumBones);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone* bone = mesh.mBones[b];
      w.Text(bone ? bone->mName.C_Str() : "");
      const ai_real* m = bone ? &bone->mOffsetMatrix.a1 : nullptr;
      for (int k = 0; k < 16; ++k) w.Real(m ? m[k] : (k % 5 == 0 ? 1.0 : 0.0));
      const unsigned weights = bone && bone->mWeights ? bone->mNumWeights : 0;
      w.Size(weights);
      for (unsigned k = 0; k < weights; ++k) w.Size(bone->mWeights[k].mVertexId), w.Real(bone->mWeights[k].mWeight);
    }
  }
  return w.out;
}


AssimpSnapshot Parse(const std::string& wire, const std::string& file) {
  Reader r(wire, file);
  if (r.Byte() != 0) throw ImportError(file, "", r.Text());
  AssimpSnapshot s;
  // Each element takes at least 8 bytes of the wire: no count can exceed what is left / 8.
  s.nodes.resize(r.Size(r.left() / 8));
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    AssimpSnapshot::Node& n = s.nodes[i];
    n.name = r.Text();
    n.parent = static_cast<int>(r.Size(i)) - 1;
    for (double& m : n.matrix) m = r.Real();
  }
  s.bones.resize(r.Size(r.left() / 8));
  for (std::string& b : s.bones) b = r.Text();
  s.not_bones.resize(r.Size(r.left() / 8));
  for (std::string& b : s.not_bones) b = r.Text();
  s.animations.resize(r.Size(r.left() / 8));
  for (AssimpSnapshot::Animation& a : s.animations) {
    a.name = r.Text();
    a.ticks_per_second = r.Real();
    a.channels.resize(r.Size(r.left() / 8));
    for (AssimpSnapshot::Channel& c : a.channels) {
      c.node = r.Text();
      for (AssimpSnapshot::Keys& k : c.paths) {
        const std::uint64_t n = r.Size(r.left() / 40);
        k.times.resize(n);
        k.values.resize(n);
        for (std::uint64_t i = 0; i < n; ++i) {
          k.times[i] = r.Real();
          for (double& v : k.values[i]) v = r.Real();
        }
      }
    }
  }
  s.numbers.resize(r.Size(r.left() / 8));
  for (auto& [k, v] : s.numbers) k = r.Text(), v = r.Real();
  s.meshes.resize(r.Size(r.left() / 8));
  for (AssimpSnapshot::Mesh& m : s.meshes) {
    m.node = static_cast<int>(r.Size(s.nodes.empty() ? 0 : s.nodes.size() - 1));
    m.positions.resize(r.Size(r.left() / 24));
    for (auto& p : m.positions)
      for (double& x : p) x = r.Real();
    m.triangles.resize(r.Size(r.left() / 8));
    for (std::uint32_t& t : m.triangles) t = static_cast<std::uint32_t>(r.Size(m.positions.empty() ? 0 : m.positions.size() - 1));
    m.bones.resize(r.Size(r.left() / 8));
    for (AssimpSnapshot::Bone& b : m.bones) {
      b.name = r.Text();
      for (double& x : b.offset) x = r.Real();
      b.weights.resize(r.Size(r.left() / 16));
      for (auto& [vertex, weight] : b.weights)
        vertex = static_cast<std::uint32_t>(r.Size(m.positions.empty() ? 0 : m.positions.size() - 1)), weight = r.Real();
    }
  }
  return s;
}

}  // namespace

AssimpSnapshot ReadAssimpSnapshot(const std::string& bytes, const std::string& file, const std::string& hint, const InputLimits& limits) {
  int fds[2];
  if (pipe(fds) != 0) throw ImportError(file, "", std::string("cannot start the Assimp reader: ") + std::strerror(errno));
  const pid_t child = fork();
  if (child < 0) {
    close(fds[0]), close(fds[1]);
    throw ImportError(file, "", std::string("cannot start the Assimp reader: ") + std::strerror(errno));
  }
  if (child == 0) {
    close(fds[0]);
    // Assimp's assertion messages are not the tool's: the parent reports a
    // dead reader in one line.
    if (const int null = open("/dev/null", O_WRONLY); null >= 0) dup2(null, 2), close(null);
    // Nor are the parent's crash handlers (a fuzzer's, a game editor's): a
    // fault in Assimp ends the child, which the parent reports.
    for (const int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) signal(sig, SIG_DFL);
    std::string wire;
    try {
      wire = Snapshot(bytes, hint, limits);
    } catch (const std::exception& e) {
      Writer w;
      w.Byte(1);
      w.Text(std::string("Assimp cannot read it: ") + e.what());
      wire = w.out;
    }
    for (std::size_t done = 0; done < wire.size();) {
      const ssize_t n = write(fds[1], wire.data() + done, wire.size() - done);
      if (n <= 0 && errno != EINTR) _exit(3);
      if (n > 0) done += static_cast<std::size_t>(n);
    }
    _exit(0);
  }
  close(fds[1]);
  std::string wire;
  char buffer[65536];
  for (;;) {
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n > 0) wire.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {}
  if (WIFSIGNALED(status))
    throw ImportError(file, "", "Assimp crashed reading it (" + std::string(strsignal(WTERMSIG(status))) + "): a malformed or unsupported file");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw ImportError(file, "", "the Assimp reader process failed");
  return Parse(wire, file);
}

}  // namespace wavanim

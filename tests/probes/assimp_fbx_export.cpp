// Whether Assimp's FBX exporter round-trips animation (docs/formats.md#fbx):
// reads FILE with Assimp, writes it with Assimp::Exporter as FMT ("fbx"
// binary, default, or "fbxa" ASCII), reads that back, and prints the take's
// timing before and after and the largest node world-position difference
// (file units) at ticks 0, 5, 10 and 20 (the nearest key at or before each).
//   g++ -O1 tests/probes/assimp_fbx_export.cpp -lassimp -o build/assimp_fbx_export
//   FMT=fbxa build/assimp_fbx_export ../shared/data/fbx/ozz/walk.fbx
#include <assimp/Importer.hpp>
#include <assimp/Exporter.hpp>
#include <assimp/scene.h>
#include <assimp/config.h>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <functional>
#include <string>
static std::map<std::string, aiVector3D> World(const aiScene* s, double t) {
  std::map<std::string, const aiNodeAnim*> ch;
  if (s->mNumAnimations) for (unsigned c = 0; c < s->mAnimations[0]->mNumChannels; ++c) ch[s->mAnimations[0]->mChannels[c]->mNodeName.C_Str()] = s->mAnimations[0]->mChannels[c];
  std::map<std::string, aiVector3D> out;
  std::function<void(const aiNode*, aiMatrix4x4)> walk = [&](const aiNode* n, aiMatrix4x4 above) {
    aiMatrix4x4 local = n->mTransformation;
    auto it = ch.find(n->mName.C_Str());
    if (it != ch.end()) {
      const aiNodeAnim* a = it->second; aiVector3D sc, p; aiQuaternion q; local.Decompose(sc, q, p);
      auto pick = [&](auto* keys, unsigned k) { unsigned i = 0; while (i + 1 < k && keys[i + 1].mTime <= t + 1e-6) ++i; return keys[i].mValue; };
      if (a->mNumPositionKeys) p = pick(a->mPositionKeys, a->mNumPositionKeys);
      if (a->mNumRotationKeys) q = pick(a->mRotationKeys, a->mNumRotationKeys);
      if (a->mNumScalingKeys) sc = pick(a->mScalingKeys, a->mNumScalingKeys);
      local = aiMatrix4x4(sc, q, p);
    }
    aiMatrix4x4 w = above * local;
    out[n->mName.C_Str()] = aiVector3D(w.a4, w.b4, w.c4);
    for (unsigned c = 0; c < n->mNumChildren; ++c) walk(n->mChildren[c], w);
  };
  walk(s->mRootNode, aiMatrix4x4());
  return out;
}
int main(int, char** argv) {
  Assimp::Importer a; a.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  const aiScene* s = a.ReadFile(argv[1], 0);
  if (!s) { std::printf("read fail %s\n", a.GetErrorString()); return 1; }
  Assimp::Exporter e;
  if (e.Export(s, getenv("FMT") ? getenv("FMT") : "fbx", "build/assimp_fbx_export_out.fbx") != AI_SUCCESS) { std::printf("export fail %s\n", e.GetErrorString()); return 1; }
  Assimp::Importer b; b.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  const aiScene* r = b.ReadFile("build/assimp_fbx_export_out.fbx", 0);
  if (!r) { std::printf("reread fail %s\n", b.GetErrorString()); return 1; }
  std::printf("anims %u -> %u, channels %u -> %u, tps %g -> %g dur %g -> %g\n", s->mNumAnimations, r->mNumAnimations, s->mNumAnimations ? s->mAnimations[0]->mNumChannels : 0, r->mNumAnimations ? r->mAnimations[0]->mNumChannels : 0, s->mNumAnimations ? s->mAnimations[0]->mTicksPerSecond : 0, r->mNumAnimations ? r->mAnimations[0]->mTicksPerSecond : 0, s->mNumAnimations ? s->mAnimations[0]->mDuration : 0, r->mNumAnimations ? r->mAnimations[0]->mDuration : 0);
  double worst = 0; std::string where;
  for (double t : {0.0, 5.0, 10.0, 20.0}) {
    auto w0 = World(s, t), w1 = World(r, t * (r->mNumAnimations ? r->mAnimations[0]->mTicksPerSecond / s->mAnimations[0]->mTicksPerSecond : 1));
    for (auto& [n, p] : w0) { auto it = w1.find(n); if (it == w1.end()) continue; double d = (p - it->second).Length(); if (d > worst) worst = d, where = n + " t" + std::to_string(t); }
  }
  std::printf("worst %g (file units) at %s\n", worst, where.c_str());
}

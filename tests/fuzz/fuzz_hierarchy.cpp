// libFuzzer, structure-aware: the input is a program that builds a joint
// hierarchy (deep chains and wide fans in a few bytes), written out as BVH,
// ASF+AMC, glTF and ACL sjson. Each must import with the joint count built
// (BVH: refused exactly when deeper than its 256 levels), export to glTF and
// BVH (refused exactly when too deep) and read back. A recursive walk
// anywhere overflows the stack on the deep chains; a quadratic one times out
// on the wide fans.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_invariants.h"
#include "wavanim/bake/export/bvh.h"
#include "wavanim/bake/export/gltf.h"
#include "wavanim/bake/import/acl_sjson.h"
#include "wavanim/bake/import/asf_amc.h"
#include "wavanim/bake/import/bvh.h"
#include "wavanim/bake/import/gltf.h"

namespace {

constexpr int kMaxJoints = 4096;

// parent[j] < j, -1 for the root (joint 0).
struct Hierarchy {
  std::vector<int> parent;
  int max_depth = 0;
};

// Bytes: < 128 add a child and descend; < 192 climb (b - 127) levels;
// < 240 add a child without descending (a fan); else a chain of (b - 239) * 64.
Hierarchy Build(const std::uint8_t* data, std::size_t size) {
  Hierarchy h;
  h.parent.push_back(-1);
  std::vector<int> depth{0};
  int current = 0;
  auto add = [&](int parent) {
    h.parent.push_back(parent);
    depth.push_back(depth[parent] + 1);
    h.max_depth = std::max(h.max_depth, depth.back());
    return static_cast<int>(h.parent.size()) - 1;
  };
  for (std::size_t i = 0; i < size && static_cast<int>(h.parent.size()) < kMaxJoints; ++i) {
    const std::uint8_t b = data[i];
    if (b < 128) {
      current = add(current);
    } else if (b < 192) {
      for (int k = 0; k < b - 127 && current > 0; ++k) current = h.parent[current];
    } else if (b < 240) {
      add(current);
    } else {
      for (int k = 0; k < (b - 239) * 64 && static_cast<int>(h.parent.size()) < kMaxJoints; ++k) current = add(current);
    }
  }
  return h;
}

std::vector<std::vector<int>> Children(const Hierarchy& h) {
  std::vector<std::vector<int>> c(h.parent.size());
  for (std::size_t j = 1; j < h.parent.size(); ++j) c[h.parent[j]].push_back(static_cast<int>(j));
  return c;
}

std::string Bvh(const Hierarchy& h) {
  const auto children = Children(h);
  std::string s = "HIERARCHY\n";
  struct Item { int joint; bool close; };
  std::vector<Item> stack{{0, false}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    if (it.close) {
      if (children[it.joint].empty()) s += "End Site\n{\nOFFSET 0 1 0\n}\n";
      s += "}\n";
      continue;
    }
    s += (it.joint == 0 ? "ROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                        : "JOINT j" + std::to_string(it.joint) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n");
    stack.push_back({it.joint, true});
    for (auto c = children[it.joint].rbegin(); c != children[it.joint].rend(); ++c) stack.push_back({*c, false});
  }
  const std::size_t values = 3 * h.parent.size() + 3;
  s += "MOTION\nFrames: 2\nFrame Time: 0.033333\n";
  for (int f = 0; f < 2; ++f) {
    for (std::size_t v = 0; v < values; ++v) s += v ? (f ? " 1" : " 0") : (f ? "1" : "0");
    s += "\n";
  }
  return s;
}

std::string AsfAmc(const Hierarchy& h) {
  const auto children = Children(h);
  std::string s = ":version 1.10\n:name fuzz\n:units\n  length 0.45\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n"
                  "  position 0 0 0\n  orientation 0 0 0\n:bonedata\n";
  for (std::size_t j = 1; j < h.parent.size(); ++j)
    s += "  begin\n    id " + std::to_string(j) + "\n    name j" + std::to_string(j) +
         "\n    direction 0 1 0\n    length 1\n    axis 0 0 0 XYZ\n    dof rx ry rz\n  end\n";
  s += ":hierarchy\n  begin\n";
  for (std::size_t j = 0; j < h.parent.size(); ++j) {
    if (children[j].empty()) continue;
    s += j == 0 ? "    root" : "    j" + std::to_string(j);
    for (const int c : children[j]) s += " j" + std::to_string(c);
    s += "\n";
  }
  s += "  end\n\n%\n:DEGREES\n";
  for (int f = 1; f <= 2; ++f) {
    s += std::to_string(f) + "\nroot 0 0 0 0 0 " + std::to_string(f) + "\n";
    for (std::size_t j = 1; j < h.parent.size(); ++j) s += "j" + std::to_string(j) + " " + std::to_string(f) + " 0 0\n";
  }
  return s;
}

std::string Gltf(const Hierarchy& h) {
  const auto children = Children(h);
  std::string s = "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[";
  for (std::size_t j = 0; j < h.parent.size(); ++j) {
    s += (j ? ",{" : "{") + std::string("\"name\":\"j") + std::to_string(j) + "\",\"translation\":[0,0.1,0]";
    if (!children[j].empty()) {
      s += ",\"children\":[";
      for (std::size_t k = 0; k < children[j].size(); ++k) s += (k ? "," : "") + std::to_string(children[j][k]);
      s += "]";
    }
    s += "}";
  }
  s += "],\"skins\":[{\"joints\":[";
  for (std::size_t j = 0; j < h.parent.size(); ++j) s += (j ? "," : "") + std::to_string(j);
  return s + "]}],\"scenes\":[{\"nodes\":[0]}]}";
}

std::string Acl(const Hierarchy& h) {
  std::string s = "version = 1\nclip = { name = \"fuzz\" num_samples = 2 sample_rate = 30 error_threshold = 0.01 }\nbones = [\n";
  for (std::size_t j = 0; j < h.parent.size(); ++j)
    s += "{ name = \"j" + std::to_string(j) + "\" parent = \"" + (j ? "j" + std::to_string(h.parent[j]) : std::string()) +
         "\" bind_translation = [ 0, 1, 0 ] }\n";
  s += "]\ntracks = [ { name = \"j0\" translations = [ [ 0, 0, 0 ], [ 1, 1, 1 ] ] } ]\n";
  return s;
}

void Check(const wavanim::ImportedClip& clip, int joints, int depth, const wavanim::ImportOptions& options) {
  wavanim::fuzz::CheckClip(clip, options);
  if (clip.clip.skeleton->joint_count() != joints) __builtin_trap();
  const bool bvh_depth_ok = depth <= wavanim::kBvhMaxDepth;
  try {
    const wavanim::ImportedClip back = wavanim::ImportBvh(wavanim::ExportBvh(clip), "back.bvh", options);
    if (!bvh_depth_ok || back.clip.skeleton->joint_count() != joints) __builtin_trap();
  } catch (const wavanim::Error&) {
    if (bvh_depth_ok) __builtin_trap();
  }
  const wavanim::ImportedClip back = wavanim::ImportGltf(wavanim::ExportGltf(clip, true), "back.glb", true, options, "/nonexistent");
  if (back.clip.skeleton->joint_count() != joints) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Hierarchy h = Build(data, size);
  const int joints = static_cast<int>(h.parent.size());
  const wavanim::ImportOptions options = wavanim::fuzz::FuzzOptions();
  try {
    const wavanim::ImportedClip bvh = wavanim::ImportBvh(Bvh(h), "h.bvh", options);
    if (h.max_depth > wavanim::kBvhMaxDepth) __builtin_trap();
    Check(bvh, joints, h.max_depth, options);
  } catch (const wavanim::ImportError& e) {
    if (h.max_depth <= wavanim::kBvhMaxDepth) __builtin_trap();
    wavanim::fuzz::CheckError(e, "h.bvh");
  }
  if (joints > 1) {  // an ASF has at least one bone besides the root
    const std::string asf_amc = AsfAmc(h);
    const std::size_t split = asf_amc.find("\n%\n");
    Check(wavanim::ImportAsfAmc(asf_amc.substr(0, split), "h.asf", asf_amc.substr(split + 3), "h.amc", options), joints, h.max_depth,
          options);
  }
  Check(wavanim::ImportGltf(Gltf(h), "h.gltf", false, options, "/nonexistent"), joints, h.max_depth, options);
  Check(wavanim::ImportAclSjson(Acl(h), "h.acl.sjson", options), joints, h.max_depth, options);
  return 0;
}

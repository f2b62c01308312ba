// What the FBX and Collada import takes from an Assimp scene, as plain data,
// read in a child process: Debian's Assimp 5.2 aborts on some malformed files
// (its ai_assert) and may crash on others, and neither may end the tool. A
// child that dies becomes an ImportError naming the file (docs/formats.md#fbx).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wavanim/base/input_limits.h"

namespace wavanim {

struct AssimpSnapshot {
  struct Node {
    std::string name;
    int parent = -1;                 // index into nodes, -1 for the root
    std::array<double, 16> matrix{}; // row-major, as aiMatrix4x4
  };
  struct Keys {
    std::vector<double> times;                  // ticks
    std::vector<std::array<double, 4>> values;  // x y z (0) or a quaternion x y z w
  };
  struct Channel {
    std::string node;
    Keys paths[3];  // position, rotation, scaling
  };
  struct Bone {
    std::string name;
    std::array<double, 16> offset{};                      // mesh space to bone space at bind, row-major
    std::vector<std::pair<std::uint32_t, double>> weights;  // (vertex, weight)
  };
  struct Mesh {
    int node = -1;                                 // the node that holds it
    std::vector<std::array<double, 3>> positions;  // in that node's frame
    std::vector<std::uint32_t> triangles;          // 3 vertex indices each (polygons as fans)
    std::vector<Bone> bones;
  };
  struct Animation {
    std::string name;
    double ticks_per_second = 0.0;  // 0: the file states none
    std::vector<Channel> channels;
  };
  std::vector<Node> nodes;            // depth-first, the root first
  std::vector<std::string> bones;     // the skins' bone names (not Assimp's stand-in skeleton mesh)
  std::vector<std::string> not_bones; // the scene's cameras and lights
  std::vector<Animation> animations;
  std::vector<std::pair<std::string, double>> numbers;  // the numeric metadata (FBX global settings)
  std::vector<Mesh> meshes;  // the skinned ones (not Assimp's stand-in skeleton mesh)

  std::optional<double> Number(const std::string& key) const;
};

// Reads `bytes` with Assimp (`hint`: "fbx", "dae") in a child process. Throws
// ImportError naming `file` when Assimp cannot read it, when the child dies,
// or for more nodes than limits.max_joints allows.
AssimpSnapshot ReadAssimpSnapshot(const std::string& bytes, const std::string& file, const std::string& hint, const InputLimits& limits);

}  // namespace wavanim

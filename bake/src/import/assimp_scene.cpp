#include "wavanim/bake/import/assimp_scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include <glm/gtc/matrix_transform.hpp>

#include "assimp_snapshot.h"
#include "resample_rate.h"

#include "wavanim/bake/folder_walk.h"
#include "wavanim/base/error.h"
#include "wavanim/base/input_limits.h"
#include "wavanim/base/number_format.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

namespace {

// The rotation taking the FBX file's axes (UpAxis, FrontAxis, CoordAxis and
// their signs) onto wavanim's: up +Y, front +Z, coord (right-hand side) +X.
glm::dmat3 FbxAxisConversion(const AssimpSnapshot& scene, const std::string& file) {
  const double axes_read[3] = {scene.Number("CoordAxis").value_or(0), scene.Number("UpAxis").value_or(1), scene.Number("FrontAxis").value_or(2)};
  const double signs[3] = {scene.Number("CoordAxisSign").value_or(1), scene.Number("UpAxisSign").value_or(1), scene.Number("FrontAxisSign").value_or(1)};
  int axes[3];
  for (int r = 0; r < 3; ++r) {
    if (!(axes_read[r] == 0 || axes_read[r] == 1 || axes_read[r] == 2))
      throw ImportError(file, "GlobalSettings", "axis settings are not X, Y or Z with a sign of +1 or -1");
    axes[r] = static_cast<int>(axes_read[r]);
  }
  glm::dmat3 m(0.0);  // m[column][row]: row r of the result reads file axis axes[r]
  for (int r = 0; r < 3; ++r) {
    if (axes[r] < 0 || axes[r] > 2 || std::abs(std::abs(signs[r]) - 1.0) > 1e-9)
      throw ImportError(file, "GlobalSettings", "axis settings are not X, Y or Z with a sign of +1 or -1");
    m[axes[r]][r] = signs[r] > 0 ? 1.0 : -1.0;
  }
  if (std::abs(glm::determinant(m) - 1.0) > 1e-9)
    throw ImportError(file, "GlobalSettings", "the up, front and coord axes are not a right-handed set (two are the same axis, or they mirror)");
  return m;
}

glm::dmat4 ToGlm(const std::array<double, 16>& a) {
  glm::dmat4 m;  // Assimp's matrices are row-major, glm's column-major
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = a[static_cast<std::size_t>(r * 4 + c)];
  return m;
}

struct Trs {
  glm::dvec3 translation{0.0}, scale{1.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
};

// A node transform as translation, rotation and scale (a negative
// determinant puts the mirror on the X scale); throws for what is not finite.
Trs Decompose(const glm::dmat4& m, const std::string& file, const std::string& where) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) throw ImportError(file, where, "transform is not finite");
  Trs x;
  x.translation = glm::dvec3(m[3]);
  x.scale = glm::dvec3(glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])), glm::length(glm::dvec3(m[2])));
  if (glm::determinant(glm::dmat3(m)) < 0) x.scale.x = -x.scale.x;
  glm::dmat3 r;
  for (int c = 0; c < 3; ++c) r[c] = x.scale[c] != 0 ? glm::dvec3(m[c]) / x.scale[c] : glm::dvec3(0.0);
  x.rotation = glm::normalize(glm::quat_cast(r));
  return x;
}

// One node's animation path, its keys in seconds.
struct PathKeys {
  std::vector<double> times;
  std::vector<glm::dvec4> values;  // xyz (w unused) or a quaternion as (x, y, z, w)
  bool quaternion = false;

  // Linear between keys (slerp along the shorter arc for rotations), the
  // nearest key outside them: what Assimp's own evaluation does between keys.
  glm::dvec4 Sample(double t) const {
    if (t <= times.front()) return values.front();
    if (t >= times.back()) return values.back();
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    const double dt = times[k + 1] - times[k];
    const double s = dt > 0 ? (t - times[k]) / dt : 0.0;
    if (!quaternion) return values[k] * (1.0 - s) + values[k + 1] * s;
    const glm::dquat a(values[k].w, values[k].x, values[k].y, values[k].z);
    glm::dquat b(values[k + 1].w, values[k + 1].x, values[k + 1].y, values[k + 1].z);
    if (glm::dot(a, b) < 0) b = -b;
    const glm::dquat q = glm::slerp(a, b, s);
    return {q.x, q.y, q.z, q.w};
  }
};

PathKeys ReadKeys(const AssimpSnapshot::Keys& keys, double seconds_per_tick, bool quaternion, const std::string& file, const std::string& where) {
  PathKeys p;
  p.quaternion = quaternion;
  p.times.reserve(keys.times.size());
  p.values.reserve(keys.times.size());
  for (std::size_t k = 0; k < keys.times.size(); ++k) {
    const double t = keys.times[k] * seconds_per_tick;
    const glm::dvec4 v(keys.values[k][0], keys.values[k][1], keys.values[k][2], keys.values[k][3]);
    if (!std::isfinite(t) || !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !std::isfinite(v.w))
      throw ImportError(file, where + " key " + std::to_string(k), "not finite");
    if (!p.times.empty() && t < p.times.back()) throw ImportError(file, where + " key " + std::to_string(k), "key times decrease");
    if (quaternion && glm::length(v) < 1e-6) throw ImportError(file, where + " key " + std::to_string(k), "zero quaternion");
    p.times.push_back(t);
    p.values.push_back(quaternion ? v / glm::length(v) : v);
  }
  return p;
}

// The node's animation in the take: its three paths (translation, rotation, scale).
struct NodeAnimation {
  PathKeys paths[3];
};

std::string Number(double value) {
  std::string out;
  AppendNumber(out, value);
  return out;
}

// Assimp's format hint for a file: its extension ("fbx", "dae"), FBX when it has none.
std::string FormatHint(const std::string& path) {
  const std::string ext = LowerExtension(path);
  return ext.empty() ? "fbx" : ext.substr(1);
}

}  // namespace

std::vector<std::string> AssimpAnimationNames(const std::string& path, const ImportOptions& options) {
  const AssimpSnapshot scene = ReadAssimpSnapshot(ReadFileBytes(path, options.limits.max_file_bytes), path, FormatHint(path), options.limits);
  std::vector<std::string> names;
  for (const AssimpSnapshot::Animation& a : scene.animations) names.push_back(a.name);
  return names;
}

ImportedClip ImportAssimpScene(const std::string& bytes, const std::string& file, const std::string& format_hint, const ImportOptions& options) {
  const AssimpSnapshot scene = ReadAssimpSnapshot(bytes, file, format_hint, options.limits);
  const bool fbx = format_hint == "fbx";
  const std::vector<AssimpSnapshot::Node>& nodes = scene.nodes;  // depth-first: parents first, the root node is node 0
  if (nodes.empty()) throw ImportError(file, "", "the scene has no nodes");
  std::unordered_map<std::string, int> node_of_name;
  for (int i = static_cast<int>(nodes.size()) - 1; i >= 0; --i) node_of_name[nodes[i].name] = i;  // the first of a name

  // The take.
  std::vector<std::string> names;
  for (const AssimpSnapshot::Animation& a : scene.animations) names.push_back(a.name);
  int take = names.empty() ? -1 : 0;
  if (!options.gltf_animation.empty()) {
    take = -1;
    for (int a = 0; a < static_cast<int>(names.size()) && take < 0; ++a)
      if (names[a] == options.gltf_animation) take = a;
    if (take < 0)
      if (const auto index = ParseInteger(options.gltf_animation); index && *index >= 0 && *index < static_cast<long long>(names.size()))
        take = static_cast<int>(*index);
    if (take < 0) throw ImportError(file, "takes", "no take named '" + options.gltf_animation + "' (inspect lists them)");
  }
  const AssimpSnapshot::Animation* animation = take >= 0 ? &scene.animations[static_cast<std::size_t>(take)] : nullptr;

  // Assimp's FBX pivot helpers ("Node_$AssimpFbx$_Rotation", ...: what it
  // cannot fold into one node, even when asked to) are never joints: each
  // belongs to the node its name starts with, and lies above it.
  auto owner_name = [](const std::string& name) {
    const std::size_t at = name.find("_$AssimpFbx$_");
    return at == std::string::npos ? std::string() : name.substr(0, at);
  };
  std::vector<char> helper(nodes.size(), 0);
  for (std::size_t n = 0; n < nodes.size(); ++n) helper[n] = !owner_name(nodes[n].name).empty();
  // Cameras and lights (and their animation) are not the character's.
  const std::unordered_set<std::string> not_bones(scene.not_bones.begin(), scene.not_bones.end());

  // Joints: the skins' bones, the animated nodes (a helper's: its owner) and
  // their ancestors, below the root node.
  std::vector<char> selected(nodes.size(), 0);
  auto select = [&](int n) {
    if (helper[n])
      if (const auto it = node_of_name.find(owner_name(nodes[n].name)); it != node_of_name.end()) n = it->second;
    if (!helper[n] && !not_bones.count(nodes[n].name)) selected[n] = 1;
  };
  for (const std::string& bone : scene.bones)
    if (const auto it = node_of_name.find(bone); it != node_of_name.end()) select(it->second);
  std::vector<NodeAnimation> node_animation(nodes.size());
  std::vector<char> animated(nodes.size(), 0);
  if (animation) {
    // Assimp gives FBX takes in frames at the file's rate; 25 ticks per second when a file states none.
    const double tps = animation->ticks_per_second > 0 ? animation->ticks_per_second : 25.0;
    if (!std::isfinite(tps)) throw ImportError(file, "takes[" + std::to_string(take) + "]", "ticks per second not finite");
    const double seconds_per_tick = 1.0 / tps;
    for (const AssimpSnapshot::Channel& channel : animation->channels) {
      const std::string where = "take '" + names[take] + "' channel '" + channel.node + "'";
      const auto it = node_of_name.find(channel.node);
      if (it == node_of_name.end()) throw ImportError(file, where, "animates a node the scene does not have");
      const int n = it->second;
      if (animated[n]) throw ImportError(file, where, "second channel for the same node");
      animated[n] = 1;
      NodeAnimation& a = node_animation[n];
      a.paths[0] = ReadKeys(channel.paths[0], seconds_per_tick, false, file, where + " position");
      a.paths[1] = ReadKeys(channel.paths[1], seconds_per_tick, true, file, where + " rotation");
      a.paths[2] = ReadKeys(channel.paths[2], seconds_per_tick, false, file, where + " scaling");
      select(n);
    }
  }
  // Ancestors, in node order (parents first, so a walk stops at a marked node
  // whose own ancestors are marked: linear); the root node only when it is
  // skinned or animated itself.
  for (std::size_t i = 1; i < nodes.size(); ++i)
    if (selected[i])
      for (int p = nodes[i].parent; p > 0 && !selected[p]; p = nodes[p].parent)
        if (!helper[p]) selected[p] = 1;
  if (std::find(selected.begin(), selected.end(), 1) == selected.end())
    throw ImportError(file, "", "no skin and no node animation: nothing to import");

  // Units and axes: metres, Y up. Assimp applies a Collada file's unit and up axis itself.
  double metres = 1.0;
  std::string unit_name = "m", unit_reason = "Collada units, applied by Assimp";
  glm::dmat4 axes(1.0);
  if (fbx) {
    const double cm_per_unit = scene.Number("UnitScaleFactor").value_or(1.0);
    if (!std::isfinite(cm_per_unit) || !(cm_per_unit > 0) || cm_per_unit > 1e6)
      throw ImportError(file, "GlobalSettings.UnitScaleFactor", "not a positive length");
    metres = cm_per_unit / 100.0;
    unit_name = cm_per_unit == 1.0 ? "cm" : cm_per_unit == 100.0 ? "m" : Number(cm_per_unit) + " cm";
    unit_reason = "UnitScaleFactor " + Number(cm_per_unit) + " in the file's global settings (cm per unit)";
    axes = glm::dmat4(FbxAxisConversion(scene, file));
  }

  // The skeleton, in node order (parents first). A joint's local transform
  // is the product of the node transforms from below its parent joint down
  // to its own node (helpers, and for a top joint the root node and the
  // axis change, included).
  auto skeleton = std::make_shared<Skeleton>();
  std::vector<int> joint_of_node(nodes.size(), -1);
  std::vector<std::vector<int>> chain;  // per joint: its nodes, top first
  std::vector<bool> top;
  std::unordered_set<std::string> joint_names;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (!selected[n]) continue;
    CheckJointCount(skeleton->joint_count() + 1, options.limits, file, "node '" + nodes[n].name + "'");
    Joint joint;
    joint.name = !nodes[n].name.empty() ? nodes[n].name : "node" + std::to_string(n);
    if (!joint_names.insert(joint.name).second) joint_names.insert(joint.name += "_node" + std::to_string(n));
    std::vector<int> nodes_of_joint = {static_cast<int>(n)};
    int p = nodes[n].parent;
    while (p >= 0 && !selected[p]) nodes_of_joint.push_back(p), p = nodes[p].parent;
    std::reverse(nodes_of_joint.begin(), nodes_of_joint.end());
    joint.parent = p >= 0 ? joint_of_node[p] : -1;
    joint_of_node[n] = skeleton->joint_count();
    chain.push_back(std::move(nodes_of_joint));
    top.push_back(joint.parent < 0);
    skeleton->joints.push_back(joint);
  }
  // A node's transform at time t (its rest transform at t < 0, or when it is not animated).
  std::vector<Trs> node_rest(nodes.size());
  for (const auto& c : chain)
    for (const int n : c) node_rest[n] = Decompose(ToGlm(nodes[n].matrix), file, "node '" + nodes[n].name + "'");
  auto node_matrix = [&](int n, double t) {
    if (t < 0 || !animated[n]) return ToGlm(nodes[n].matrix);
    Trs x = node_rest[n];
    const NodeAnimation& a = node_animation[n];
    if (!a.paths[0].times.empty()) x.translation = glm::dvec3(a.paths[0].Sample(t));
    if (!a.paths[1].times.empty()) {
      const glm::dvec4 q = a.paths[1].Sample(t);
      x.rotation = glm::dquat(q.w, q.x, q.y, q.z);
    }
    if (!a.paths[2].times.empty()) x.scale = glm::dvec3(a.paths[2].Sample(t));
    return glm::translate(glm::dmat4(1.0), x.translation) * glm::dmat4(glm::mat3_cast(x.rotation)) * glm::scale(glm::dmat4(1.0), x.scale);
  };
  auto joint_local = [&](int j, double t) {
    glm::dmat4 m = top[j] ? axes : glm::dmat4(1.0);
    for (const int n : chain[j]) m = m * node_matrix(n, t);
    Trs x = Decompose(m, file, "joint '" + skeleton->joints[j].name + "'");
    x.translation *= metres;
    return x;
  };
  for (int j = 0; j < skeleton->joint_count(); ++j) {
    const Trs rest = joint_local(j, -1.0);
    skeleton->joints[j].rest.translation = glm::vec3(rest.translation);
    skeleton->joints[j].rest.rotation = glm::quat(rest.rotation);
    skeleton->joints[j].rest.scale = glm::vec3(rest.scale);
  }

  // The clip's time range and rate: the densest key rate, whole Hz when within 0.1 %.
  double start = 0.0, end = 0.0, densest = 0.0;
  bool any_key = false;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (const PathKeys& p : node_animation[n].paths) {
      if (p.times.empty() || !animated[n]) continue;
      if (!any_key) start = p.times.front(), end = p.times.back(), any_key = true;
      start = std::min(start, p.times.front());
      end = std::max(end, p.times.back());
      const double span = p.times.back() - p.times.front();
      if (p.times.size() >= 2 && span > 1e-9) densest = std::max(densest, (p.times.size() - 1) / span);
    }
  const double rate = ResampleRate(options.gltf_sample_rate, densest, file);
  const double frames_f = std::round((end - start) * rate) + 1.0;
  if (!(frames_f <= double(options.limits.max_frames)))
    throw ImportError(file, "", "the take resampled at " + Number(rate) + " Hz is over the cap of " + std::to_string(options.limits.max_frames) +
                                    " frames (--max-frames, or a lower --gltf-fps)");
  const int frames = static_cast<int>(frames_f);
  CheckFrameCount(frames, 10LL * skeleton->joint_count(), options.limits, file, "");

  // Every joint whose chain is animated, at every frame; then a channel per
  // path that moves or differs from the rest value.
  std::vector<std::vector<Trs>> sampled(static_cast<std::size_t>(skeleton->joint_count()));
  for (int j = 0; j < skeleton->joint_count(); ++j) {
    if (std::none_of(chain[j].begin(), chain[j].end(), [&](int n) { return animated[n] != 0; })) continue;
    sampled[j].resize(static_cast<std::size_t>(frames));
    glm::dquat previous = glm::dquat(skeleton->joints[j].rest.rotation);
    for (int f = 0; f < frames; ++f) {
      Trs x = joint_local(j, start + f / rate);
      if (glm::dot(x.rotation, previous) < 0) x.rotation = -x.rotation;  // consecutive quaternions in one hemisphere
      previous = x.rotation;
      sampled[j][f] = x;
    }
  }
  struct Track {
    int joint = 0, path = 0, first_channel = 0;
  };
  std::vector<Track> tracks;
  for (int j = 0; j < skeleton->joint_count(); ++j) {
    if (sampled[j].empty()) continue;
    const Transform& rest = skeleton->joints[j].rest;
    const double length = std::max(1e-3, double(glm::length(rest.translation)));
    for (int path = 0; path < 3; ++path) {
      bool moves = false;
      for (const Trs& x : sampled[j]) {
        const double d = path == 0   ? glm::length(x.translation - glm::dvec3(rest.translation)) / length
                         : path == 1 ? 1.0 - std::abs(glm::dot(x.rotation, glm::dquat(rest.rotation)))
                                     : glm::length(x.scale - glm::dvec3(rest.scale));
        moves = moves || d > 1e-7;
      }
      if (!moves) continue;
      tracks.push_back({j, path, skeleton->channel_count()});
      const int base = path == 0 ? static_cast<int>(ChannelType::kTranslationX) : path == 1 ? static_cast<int>(ChannelType::kQuaternionX) : static_cast<int>(ChannelType::kScaleX);
      for (int c = 0; c < (path == 1 ? 4 : 3); ++c) skeleton->channels.push_back({j, static_cast<ChannelType>(base + c)});
    }
  }
  if (const std::string problem = skeleton->Finalize(); !problem.empty()) throw ImportError(file, "", problem);

  ImportedClip result;
  result.source.format = fbx ? SourceFormat::kFbx : SourceFormat::kCollada;
  result.source.path = file;
  result.source.unit_in_metres = metres;
  result.source.unit_name = unit_name;
  result.source.unit_reason = unit_reason;
  result.source.animation_names = names;
  if (animation) result.source.animation_name = names[take].empty() ? std::to_string(take) : names[take];
  Clip& clip = result.clip;
  clip.skeleton = skeleton;
  clip.sample_rate = rate;
  clip.Allocate(frames);
  for (const Track& t : tracks)
    for (int f = 0; f < frames; ++f) {
      const Trs& x = sampled[t.joint][f];
      const double xyzw[4] = {x.rotation.x, x.rotation.y, x.rotation.z, x.rotation.w};
      for (int c = 0; c < (t.path == 1 ? 4 : 3); ++c)
        clip.channel(t.first_channel + c)[f] = static_cast<float>(t.path == 0 ? x.translation[c] : t.path == 1 ? xyzw[c] : x.scale[c]);
    }
  if (const std::string problem = clip.Validate(); !problem.empty()) throw ImportError(file, "", problem);
  return result;
}

std::vector<SkinnedMesh> ReadAssimpSkinnedMeshes(const ImportedClip& clip, const ImportOptions& options) {
  const std::string& path = clip.source.path;
  const bool fbx = clip.source.format == SourceFormat::kFbx;
  if (!fbx && clip.source.format != SourceFormat::kCollada) throw ImportError(path, "", "not a clip imported from FBX or Collada");
  const AssimpSnapshot scene = ReadAssimpSnapshot(ReadFileBytes(path, options.limits.max_file_bytes), path, fbx ? "fbx" : "dae", options.limits);
  if (scene.meshes.empty()) throw ImportError(path, "", "no skinned mesh");
  // File coordinates to the clip's model space: the axis change, then metres.
  glm::dmat4 to_model(1.0);
  if (fbx) to_model = glm::scale(glm::dmat4(1.0), glm::dvec3(clip.source.unit_in_metres)) * glm::dmat4(FbxAxisConversion(scene, path));
  // A bone's own coordinates are the file's scaled to metres (its frame already carries the axis change).
  const glm::dmat4 to_metres = glm::scale(glm::dmat4(1.0), glm::dvec3(fbx ? clip.source.unit_in_metres : 1.0));
  std::vector<glm::dmat4> global(scene.nodes.size());  // each node's bind transform, file coordinates
  for (std::size_t n = 0; n < scene.nodes.size(); ++n)
    global[n] = (scene.nodes[n].parent >= 0 ? global[static_cast<std::size_t>(scene.nodes[n].parent)] : glm::dmat4(1.0)) * ToGlm(scene.nodes[n].matrix);
  const Skeleton& skeleton = *clip.clip.skeleton;
  std::vector<SkinnedMesh> out;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const AssimpSnapshot::Mesh& mesh = scene.meshes[m];
    const std::string where = "mesh " + std::to_string(m);
    SkinnedMesh skinned;
    const glm::dmat4 mesh_to_model = to_model * global[static_cast<std::size_t>(mesh.node)];
    for (const auto& p : mesh.positions) {
      const glm::dvec4 q = mesh_to_model * glm::dvec4(p[0], p[1], p[2], 1.0);
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) throw ImportError(path, where, "vertex position not finite");
      skinned.positions.emplace_back(q);
    }
    skinned.triangles = mesh.triangles;
    skinned.inverse_bind.assign(static_cast<std::size_t>(skeleton.joint_count()), glm::mat4(1.0f));
    std::vector<std::vector<std::pair<double, int>>> influences(mesh.positions.size());
    const glm::dmat4 model_to_mesh = glm::inverse(mesh_to_model);
    for (const AssimpSnapshot::Bone& bone : mesh.bones) {
      const int joint = skeleton.FindJoint(bone.name);
      if (joint < 0) throw ImportError(path, where + " bone '" + bone.name + "'", "is not a joint of the clip");
      skinned.inverse_bind[static_cast<std::size_t>(joint)] = glm::mat4(to_metres * ToGlm(bone.offset) * model_to_mesh);
      for (const auto& [vertex, weight] : bone.weights)
        if (std::isfinite(weight) && weight > 0) influences[vertex].emplace_back(weight, joint);
    }
    for (auto& list : influences) {
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      std::array<std::int32_t, 4> joints{0, 0, 0, 0};
      glm::vec4 weights(0.0f);
      double total = 0.0;
      for (std::size_t k = 0; k < std::min<std::size_t>(4, list.size()); ++k) total += list[k].first;
      for (std::size_t k = 0; k < std::min<std::size_t>(4, list.size()); ++k)
        joints[k] = list[k].second, weights[static_cast<int>(k)] = static_cast<float>(list[k].first / total);
      if (list.empty()) weights.x = 1.0f;
      skinned.joints.push_back(joints);
      skinned.weights.push_back(weights);
    }
    out.push_back(std::move(skinned));
  }
  return out;
}

ImportedClip ImportAssimpFile(const std::string& path, const ImportOptions& options) {
  const std::string bytes = ReadFileBytes(path, options.limits.max_file_bytes);
  return ImportAssimpScene(bytes, path, FormatHint(path), options);
}

}  // namespace wavanim

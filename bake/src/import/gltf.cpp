#include "wavanim/bake/import/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <filesystem>
#include <limits>
#include <unordered_set>

#include "gltf_accessor.h"
#include "gltf_document.h"
#include "resample_rate.h"
#include "wavanim/base/error.h"
#include "wavanim/base/input_limits.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

namespace {

// Events of an animation (docs/formats.md#gltf-events): extras {"events":
// [{"time": s, "name": n, "kind": "event" | "sync"}]}, times on the file's
// timeline, made relative to the clip's first key `start`.
std::vector<AnnotatedEvent> ReadAnimationEvents(const tinygltf::Value& extras, const std::string& file, const std::string& where,
                                                double start, double duration) {
  std::vector<AnnotatedEvent> events;
  if (!extras.IsObject() || !extras.Has("events")) return events;
  const tinygltf::Value& list = extras.Get("events");
  if (!list.IsArray()) throw ImportError(file, where, "expected an array");
  if (list.ArrayLen() > 0xFFFF) throw ImportError(file, where, "more than 65535 events");
  for (std::size_t i = 0; i < list.ArrayLen(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const tinygltf::Value& e = list.Get(static_cast<int>(i));
    if (!e.IsObject() || !e.Has("time") || !e.Get("time").IsNumber()) throw ImportError(file, at + ".time", "expected a number");
    if (!e.Has("name") || !e.Get("name").IsString()) throw ImportError(file, at + ".name", "expected a string");
    AnnotatedEvent event;
    event.time = e.Get("time").GetNumberAsDouble() - start;
    if (!std::isfinite(event.time) || event.time < -1e-6 || event.time > duration + 1e-6)
      throw ImportError(file, at + ".time", "outside the animation's [" + std::to_string(start) + ", " + std::to_string(start + duration) + "] s");
    event.time = std::clamp(event.time, 0.0, duration);
    event.name = e.Get("name").Get<std::string>();
    if (std::string problem = EventNameProblem(event.name); !problem.empty()) throw ImportError(file, at + ".name", problem);
    if (e.Has("kind")) {
      const std::optional<ClipEventKind> kind = EventKindFromName(e.Get("kind").IsString() ? e.Get("kind").Get<std::string>() : std::string());
      if (!kind) throw ImportError(file, at + ".kind", "expected \"event\" or \"sync\"");
      event.kind = *kind;
    }
    events.push_back(std::move(event));
  }
  return events;
}

// Images are kept as bytes, never decoded (see tinygltf_implementation.cpp).
bool KeepImageUndecoded(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                        void*) {
  return true;
}

// One animation sampler, decoded: key times and values (for CUBICSPLINE:
// in-tangent, value, out-tangent per key).
struct Track {
  int joint = 0;
  int path = 0;  // 0 translation, 1 rotation, 2 scale
  int components = 3;
  enum class Interpolation { kLinear, kStep, kCubic } interpolation = Interpolation::kLinear;
  std::vector<float> times;
  std::vector<float> values;

  // Value at time t (clamped to the key range) into out[0..components).
  void Sample(double t, float* out) const {
    const std::size_t n = times.size();
    const int stride = interpolation == Interpolation::kCubic ? 3 : 1;
    auto value = [&](std::size_t key, int c) {
      return values[(key * stride + (stride == 3 ? 1 : 0)) * components + c];
    };
    if (n == 1 || t <= times.front()) {
      for (int c = 0; c < components; ++c) out[c] = value(0, c);
      return;
    }
    if (t >= times.back()) {
      for (int c = 0; c < components; ++c) out[c] = value(n - 1, c);
      return;
    }
    // The key interval [k, k+1] holding t. Clamped because t < times.back()
    // in double does not imply float(t) < times.back().
    const std::size_t upper = static_cast<std::size_t>(
        std::upper_bound(times.begin(), times.end(), static_cast<float>(t)) - times.begin());
    const std::size_t k = std::min(std::max<std::size_t>(upper, 1), n - 1) - 1;
    const double t0 = times[k], t1 = times[k + 1], dt = t1 - t0;
    const double s = dt > 0 ? std::clamp((t - t0) / dt, 0.0, 1.0) : 0.0;
    if (interpolation == Interpolation::kStep || dt <= 0) {
      for (int c = 0; c < components; ++c) out[c] = value(k, c);
      return;
    }
    if (interpolation == Interpolation::kCubic) {
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      for (int c = 0; c < components; ++c) {
        const double out_tangent = values[(k * 3 + 2) * components + c];
        const double in_tangent = values[((k + 1) * 3 + 0) * components + c];
        out[c] = static_cast<float>(h00 * value(k, c) + h10 * dt * out_tangent + h01 * value(k + 1, c) + h11 * dt * in_tangent);
      }
      if (components == 4) Normalize(out);
      return;
    }
    if (components == 4) {  // slerp along the shorter arc
      glm::dquat a(value(k, 3), value(k, 0), value(k, 1), value(k, 2));
      glm::dquat b(value(k + 1, 3), value(k + 1, 0), value(k + 1, 1), value(k + 1, 2));
      if (glm::dot(a, b) < 0) b = -b;
      const double cos_theta = std::clamp(glm::dot(a, b) / (glm::length(a) * glm::length(b)), -1.0, 1.0);
      glm::dquat q;
      if (cos_theta > 1.0 - 1e-9) {
        q = glm::normalize(a * (1.0 - s) + b * s);
      } else {
        const double theta = std::acos(cos_theta);
        q = (a * std::sin((1.0 - s) * theta) + b * std::sin(s * theta)) / std::sin(theta);
      }
      q = glm::normalize(q);
      out[0] = static_cast<float>(q.x), out[1] = static_cast<float>(q.y), out[2] = static_cast<float>(q.z), out[3] = static_cast<float>(q.w);
      return;
    }
    for (int c = 0; c < components; ++c) out[c] = static_cast<float>((1 - s) * value(k, c) + s * value(k + 1, c));
  }

  static void Normalize(float* q) {
    const double len = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
    if (len > 0)
      for (int c = 0; c < 4; ++c) q[c] = static_cast<float>(q[c] / len);
  }
};

// The rest transform of a node: its TRS, or its matrix decomposed.
Transform NodeRest(const tinygltf::Node& node, const std::string& file, int index) {
  Transform x;
  const std::string where = "nodes[" + std::to_string(index) + "]";
  auto check = [&](const std::vector<double>& v, std::size_t n, const char* name) {
    if (!v.empty() && v.size() != n) throw ImportError(file, where + "." + name, "expected " + std::to_string(n) + " numbers");
    for (const double d : v)
      if (!std::isfinite(d)) throw ImportError(file, where + "." + name, "not finite");
  };
  check(node.matrix, 16, "matrix");
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  if (node.matrix.size() == 16) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[c * 4 + r];
    glm::dvec3 scale(glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])), glm::length(glm::dvec3(m[2])));
    if (glm::determinant(glm::dmat3(m)) < 0) scale.x = -scale.x;
    glm::dmat3 r;
    for (int c = 0; c < 3; ++c) r[c] = scale[c] != 0 ? glm::dvec3(m[c]) / scale[c] : glm::dvec3(0.0);
    x.rotation = glm::quat(glm::normalize(glm::quat_cast(r)));
    x.translation = glm::vec3(glm::dvec3(m[3]));
    x.scale = glm::vec3(scale);
    return x;
  }
  if (node.translation.size() == 3)
    x.translation = glm::vec3(float(node.translation[0]), float(node.translation[1]), float(node.translation[2]));
  if (node.rotation.size() == 4) {
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (glm::length(q) < 1e-6) throw ImportError(file, where + ".rotation", "zero quaternion");
    x.rotation = glm::quat(glm::normalize(q));
  }
  if (node.scale.size() == 3) x.scale = glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2]));
  return x;
}

// External buffers: regular files only (not devices or fifos), inside the
// allowed folder (symlinks resolved first), within the input size cap.
struct BufferReadPolicy {
  std::string root;  // resolved (canonical) only when a file is read
  std::uint64_t max_bytes = 0;
  std::string refused;  // the first path refused for lying outside `root`
};

bool IsInside(const std::filesystem::path& path, const std::filesystem::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p) {
    if (r->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

bool ReadConfinedFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user_data) {
  auto& policy = *static_cast<BufferReadPolicy*>(user_data);
  std::error_code ec, root_ec;
  const std::filesystem::path real = std::filesystem::canonical(path, ec);
  const std::filesystem::path root = std::filesystem::canonical(policy.root, root_ec);
  if (ec || root_ec || !IsInside(real, root)) {
    if (policy.refused.empty()) policy.refused = path;
    if (err) *err += "outside the glTF's folder\n";
    return false;
  }
  try {
    const std::string bytes = ReadFileBytes(real.string(), policy.max_bytes);
    out->assign(bytes.begin(), bytes.end());
  } catch (const ImportError& e) {
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
  return true;
}

// tinygltf parses JSON recursively: a document nested deeper than this is
// refused before it reaches the parser (a glTF needs a dozen levels).
constexpr int kMaxJsonDepth = 128;

// The JSON text of a .gltf, or the JSON chunk of a .glb (empty when the
// header is malformed: the loader then reports that itself).
std::string_view JsonText(const std::string& bytes, bool binary) {
  if (!binary) return bytes;
  if (bytes.size() < 20) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  if (length > bytes.size() - 20) return {};
  return std::string_view(bytes).substr(20, length);
}

// Throws when arrays and objects nest deeper than kMaxJsonDepth (an iterative
// scan that skips strings).
void CheckJsonDepth(std::string_view json, const std::string& file) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw ImportError(file, "byte " + std::to_string(i), "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace

std::shared_ptr<GltfDocument> LoadGltfDocument(const std::string& bytes, const std::string& file_name,
                                               const std::string& base_dir, bool binary, const ImportOptions& options) {
  CheckJsonDepth(JsonText(bytes, binary), file_name);
  auto doc = std::make_shared<GltfDocument>();
  doc->binary = binary;
  BufferReadPolicy policy;
  policy.max_bytes = options.limits.max_file_bytes;
  policy.root = options.gltf_file_root.empty() ? (base_dir.empty() ? "." : base_dir) : options.gltf_file_root;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&KeepImageUndecoded, nullptr);
  loader.SetFsCallbacks({&tinygltf::FileExists, &tinygltf::ExpandFilePath, &ReadConfinedFile, &tinygltf::WriteWholeFile, &policy});
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromMemory(&doc->model, &err, &warn,
                                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned int>(bytes.size()), base_dir)
                         : loader.LoadASCIIFromString(&doc->model, &err, &warn, bytes.data(),
                                                      static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok && !policy.refused.empty())
    throw ImportError(file_name, "buffers", "external buffer '" + ElideForMessage(policy.refused, 120) +
                                                "' is outside the glTF's folder (--allow-files-under DIR allows it)");
  if (!ok) {
    std::string message = err.empty() ? "not a valid glTF file" : err;
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    for (char& c : message)
      if (c == '\n') c = ';';
    throw ImportError(file_name, "", message);
  }
  return doc;
}

ImportedClip ImportGltf(const std::string& bytes, const std::string& file, bool binary, const ImportOptions& options,
                        const std::string& base_dir) {
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) throw ImportError(file, "", "file too large");
  std::shared_ptr<GltfDocument> doc = LoadGltfDocument(bytes, file, base_dir, binary, options);
  const tinygltf::Model& model = doc->model;
  const int node_count = static_cast<int>(model.nodes.size());

  // Parents from children lists: every index in range, at most one parent, no cycle.
  std::vector<int> parent(node_count, -1);
  for (int i = 0; i < node_count; ++i) {
    const auto& children = model.nodes[i].children;
    for (std::size_t k = 0; k < children.size(); ++k) {
      const int c = children[k];
      const std::string where = "nodes[" + std::to_string(i) + "].children[" + std::to_string(k) + "]";
      if (c < 0 || c >= node_count) throw ImportError(file, where, "node index " + std::to_string(c) + " out of range");
      if (c == i) throw ImportError(file, where, "node is its own child");
      if (parent[c] >= 0)
        throw ImportError(file, where, "node " + std::to_string(c) + " has two parents (" + std::to_string(parent[c]) +
                                           " and " + std::to_string(i) + ")");
      parent[c] = i;
    }
  }
  {  // A cycle: a walk up from a node comes back to a node of the same walk. Each node is walked once (linear).
    std::vector<int> walk_of(node_count, -1);
    for (int i = 0; i < node_count; ++i) {
      int p = i;
      while (p >= 0 && walk_of[p] < 0) walk_of[p] = i, p = parent[p];
      if (p >= 0 && walk_of[p] == i) throw ImportError(file, "nodes[" + std::to_string(i) + "]", "node hierarchy has a cycle");
    }
  }

  // The animation.
  int animation_index = -1;
  if (!model.animations.empty()) {
    animation_index = 0;
    if (!options.gltf_animation.empty()) {
      animation_index = -1;
      for (int a = 0; a < static_cast<int>(model.animations.size()); ++a)
        if (model.animations[a].name == options.gltf_animation) animation_index = a;
      if (animation_index < 0) {
        const auto as_index = ParseInteger(options.gltf_animation);
        if (as_index && *as_index >= 0 && *as_index < static_cast<long long>(model.animations.size()))
          animation_index = static_cast<int>(*as_index);
      }
      if (animation_index < 0) throw ImportError(file, "animations", "no animation named '" + options.gltf_animation + "'");
    }
  }

  // Which nodes are joints: skin joints, animated nodes, and their ancestors.
  std::vector<char> selected(node_count, 0);
  for (std::size_t s = 0; s < model.skins.size(); ++s) {
    for (std::size_t k = 0; k < model.skins[s].joints.size(); ++k) {
      const int j = model.skins[s].joints[k];
      if (j < 0 || j >= node_count)
        throw ImportError(file, "skins[" + std::to_string(s) + "].joints[" + std::to_string(k) + "]", "node index out of range");
      selected[j] = 1;
    }
  }
  if (animation_index >= 0) {
    const auto& anim = model.animations[animation_index];
    for (std::size_t c = 0; c < anim.channels.size(); ++c) {
      const int n = anim.channels[c].target_node;
      const std::string& p = anim.channels[c].target_path;
      if (p != "translation" && p != "rotation" && p != "scale") continue;  // morph weights: not skeletal
      if (n < 0 || n >= node_count)
        throw ImportError(file, "animations[" + std::to_string(animation_index) + "].channels[" + std::to_string(c) + "].target.node",
                          "node index out of range");
      selected[n] = 1;
    }
  }
  for (int i = 0; i < node_count; ++i)  // ancestors; a marked ancestor has its own marked (linear)
    if (selected[i] == 1)
      for (int p = parent[i]; p >= 0 && selected[p] != 2; p = parent[p]) selected[p] = 2;
  for (char& s : selected) s = s != 0;
  if (std::find(selected.begin(), selected.end(), 1) == selected.end())
    throw ImportError(file, "", "no skin and no node animation: nothing to import");

  // Depth-first order from the roots, parents before children.
  auto skeleton = std::make_shared<Skeleton>();
  std::vector<int> joint_of_node(node_count, -1), node_of_joint;
  std::vector<int> stack;
  std::unordered_set<std::string> names;
  for (int i = node_count - 1; i >= 0; --i)
    if (parent[i] < 0 && selected[i]) stack.push_back(i);
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    CheckJointCount(skeleton->joint_count() + 1, options.limits, file, "nodes[" + std::to_string(n) + "]");
    Joint joint;
    joint.name = model.nodes[n].name.empty() ? "node" + std::to_string(n) : model.nodes[n].name;
    if (!names.insert(joint.name).second) {  // glTF names need not be unique
      joint.name += "_node" + std::to_string(n);
      names.insert(joint.name);
    }
    joint.parent = parent[n] >= 0 ? joint_of_node[parent[n]] : -1;
    joint.rest = NodeRest(model.nodes[n], file, n);
    joint_of_node[n] = skeleton->joint_count();
    node_of_joint.push_back(n);
    skeleton->joints.push_back(joint);
    const auto& children = model.nodes[n].children;
    for (auto it = children.rbegin(); it != children.rend(); ++it)
      if (selected[*it]) stack.push_back(*it);
  }

  // Decode the animation's tracks.
  const AccessorReader reader(model, file);
  std::vector<Track> tracks;
  std::unordered_set<std::int64_t> targets;  // joint * 3 + path
  if (animation_index >= 0) {
    const auto& anim = model.animations[animation_index];
    const std::string anim_path = "animations[" + std::to_string(animation_index) + "]";
    for (std::size_t c = 0; c < anim.channels.size(); ++c) {
      const auto& ch = anim.channels[c];
      const std::string where = anim_path + ".channels[" + std::to_string(c) + "]";
      Track track;
      if (ch.target_path == "translation") track.path = 0, track.components = 3;
      else if (ch.target_path == "rotation") track.path = 1, track.components = 4;
      else if (ch.target_path == "scale") track.path = 2, track.components = 3;
      else continue;
      track.joint = joint_of_node[ch.target_node];
      if (!targets.insert(std::int64_t{track.joint} * 3 + track.path).second)
        throw ImportError(file, where, "second channel for the same node and path");
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size()))
        throw ImportError(file, where + ".sampler", "sampler index out of range");
      const auto& sampler = anim.samplers[ch.sampler];
      const std::string sampler_path = anim_path + ".samplers[" + std::to_string(ch.sampler) + "]";
      if (sampler.interpolation == "STEP") track.interpolation = Track::Interpolation::kStep;
      else if (sampler.interpolation == "CUBICSPLINE") track.interpolation = Track::Interpolation::kCubic;
      else if (sampler.interpolation.empty() || sampler.interpolation == "LINEAR") track.interpolation = Track::Interpolation::kLinear;
      else throw ImportError(file, sampler_path + ".interpolation", "unknown interpolation '" + sampler.interpolation + "'");
      track.times = reader.Read(sampler.input, 1, sampler_path + ".input");
      track.values = reader.Read(sampler.output, track.components, sampler_path + ".output");
      if (track.times.empty()) throw ImportError(file, sampler_path + ".input", "no keyframes");
      for (std::size_t k = 1; k < track.times.size(); ++k)
        if (track.times[k] < track.times[k - 1])
          throw ImportError(file, sampler_path + ".input", "key times decrease at key " + std::to_string(k));
      const std::size_t expected = track.times.size() * (track.interpolation == Track::Interpolation::kCubic ? 3 : 1);
      if (track.values.size() != expected * track.components)
        throw ImportError(file, sampler_path + ".output", "has " + std::to_string(track.values.size() / track.components) +
                                                              " elements, expected " + std::to_string(expected));
      tracks.push_back(std::move(track));
    }
  }

  // Sample rate and range. A sampler's key rate is its mean, (keys - 1) /
  // (last - first), which is exact for uniformly keyed tracks whatever the
  // float rounding of their times; the clip takes the densest, snapped to a
  // whole number of Hz when within 0.1% of one, clamped to [0.01, 480] Hz.
  double start = 0.0, end = 0.0, densest = 0.0;
  if (!tracks.empty()) {
    start = std::numeric_limits<double>::infinity();
    end = -start;
    for (const Track& t : tracks) {
      start = std::min<double>(start, t.times.front());
      end = std::max<double>(end, t.times.back());
      const double span = double(t.times.back()) - t.times.front();
      if (t.times.size() >= 2 && span > 1e-6) densest = std::max(densest, (t.times.size() - 1) / span);
    }
  }
  const double rate = ResampleRate(options.gltf_sample_rate, densest, file);
  // The resampled length is checked against the caps before anything is allocated.
  const double frames_f = std::round((end - start) * rate) + 1.0;
  const std::string resampling = "animation resampled at " + std::to_string(rate) + " Hz";
  if (!(frames_f <= double(options.limits.max_frames)))
    throw ImportError(file, "", resampling + " is " + (std::isfinite(frames_f) ? std::to_string(static_cast<long long>(frames_f)) : std::string("unbounded")) +
                                    " frames, over the cap of " + std::to_string(options.limits.max_frames) + " (--max-frames, or a lower --gltf-fps)");
  const int frames = static_cast<int>(frames_f);
  long long channel_total = 0;
  for (const Track& t : tracks) channel_total += t.components;
  CheckFrameCount(frames, channel_total, options.limits, file, "");

  // Channels: per joint, translation, rotation (quaternion), scale.
  std::vector<int> first_channel(tracks.size());
  std::vector<std::size_t> order(tracks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::tie(tracks[a].joint, tracks[a].path) < std::tie(tracks[b].joint, tracks[b].path);
  });
  for (const std::size_t i : order) {
    const Track& t = tracks[i];
    first_channel[i] = skeleton->channel_count();
    const int base = t.path == 0 ? static_cast<int>(ChannelType::kTranslationX)
                                 : t.path == 1 ? static_cast<int>(ChannelType::kQuaternionX) : static_cast<int>(ChannelType::kScaleX);
    for (int c = 0; c < t.components; ++c) skeleton->channels.push_back({t.joint, static_cast<ChannelType>(base + c)});
  }
  if (const std::string problem = skeleton->Finalize(); !problem.empty()) throw ImportError(file, "", problem);

  ImportedClip result;
  result.source.format = SourceFormat::kGltf;
  result.source.path = file;
  result.source.unit_in_metres = 1.0;
  result.source.unit_name = "m";
  result.source.unit_reason = "glTF units are metres (specification)";
  result.source.gltf = doc;
  result.source.gltf_nodes = node_of_joint;
  for (const auto& a : model.animations) result.source.animation_names.push_back(a.name);
  if (animation_index >= 0) {
    const auto& name = model.animations[animation_index].name;
    result.source.animation_name = name.empty() ? std::to_string(animation_index) : name;
    result.events = ReadAnimationEvents(model.animations[animation_index].extras, file,
                                        "animations[" + std::to_string(animation_index) + "].extras.events", start,
                                        (frames - 1) / rate);
  }
  Clip& clip = result.clip;
  clip.skeleton = skeleton;
  clip.sample_rate = rate;
  clip.Allocate(frames);
  float value[4];
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    for (int f = 0; f < frames; ++f) {
      t.Sample(start + f / rate, value);
      if (t.components == 4 && f > 0) {  // keep consecutive quaternions in one hemisphere
        double dot = 0;
        for (int c = 0; c < 4; ++c) dot += double(value[c]) * clip.channel(first_channel[i] + c)[f - 1];
        if (dot < 0)
          for (float& v : value) v = -v;
      }
      for (int c = 0; c < t.components; ++c) clip.channel(first_channel[i] + c)[f] = value[c];
    }
  }
  if (const std::string problem = clip.Validate(); !problem.empty()) throw ImportError(file, "", problem);
  return result;
}

ImportedClip ImportGltfFile(const std::string& path, const ImportOptions& options) {
  const std::string bytes = ReadFileBytes(path, options.limits.max_file_bytes);
  const bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  return ImportGltf(bytes, path, binary, options, base_dir);
}

}  // namespace wavanim

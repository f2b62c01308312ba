#include "wavanim/bake/export/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "../import/gltf_document.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/utf8.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim {

namespace {

bool KeepImageAsIs(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) { return true; }

// Appends float data to buffer 0 as a new bufferView + accessor; returns the accessor index.
int AppendFloats(tinygltf::Model& model, const std::vector<float>& data, int type, bool with_min_max) {
  if (model.buffers.empty()) model.buffers.emplace_back();
  std::vector<unsigned char>& bytes = model.buffers[0].data;
  while (bytes.size() % 4) bytes.push_back(0);
  const std::size_t offset = bytes.size();
  bytes.resize(offset + data.size() * sizeof(float));
  std::memcpy(bytes.data() + offset, data.data(), data.size() * sizeof(float));

  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = data.size() * sizeof(float);
  model.bufferViews.push_back(view);

  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = type;
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type));
  accessor.count = data.size() / static_cast<std::size_t>(components);
  if (with_min_max && !data.empty()) {
    accessor.minValues.assign(components, 1e300);
    accessor.maxValues.assign(components, -1e300);
    for (std::size_t i = 0; i < data.size(); ++i) {
      const int c = static_cast<int>(i % components);
      accessor.minValues[c] = std::min<double>(accessor.minValues[c], data[i]);
      accessor.maxValues[c] = std::max<double>(accessor.maxValues[c], data[i]);
    }
  }
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

// tinygltf writes an integer accessor's min/max as static_cast<int>, undefined
// for values out of int's range: the source's bounds are clamped to what the
// component type can hold (outside it they are invalid anyway).
void ClampIntegerBounds(tinygltf::Model& model) {
  for (tinygltf::Accessor& a : model.accessors) {
    double lo = 0, hi = 0;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_BYTE: lo = -128, hi = 127; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: lo = 0, hi = 255; break;
      case TINYGLTF_COMPONENT_TYPE_SHORT: lo = -32768, hi = 32767; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: lo = 0, hi = 65535; break;
      case TINYGLTF_COMPONENT_TYPE_FLOAT: continue;
      default: lo = 0, hi = 2147483647; break;  // UNSIGNED_INT (and invalid types), as int holds it
    }
    for (auto* values : {&a.minValues, &a.maxValues})
      for (double& v : *values) v = std::isfinite(v) ? std::clamp(v, lo, hi) : lo;
  }
}

// tinygltf writes an object with no members (a scene without nodes, an empty
// sampler) as null, which readers, tinygltf included, refuse; such entries of
// the top-level arrays are written as {} instead.
// Returns the fixed text, or an empty string when there was nothing to fix.
std::string ReplaceNullEntries(std::string_view json_text, bool pretty) {
  nlohmann::json doc = nlohmann::json::parse(json_text.begin(), json_text.end());
  bool changed = false;
  for (auto& [key, value] : doc.items()) {
    if (!value.is_array()) continue;
    for (auto& entry : value)
      if (entry.is_null()) entry = nlohmann::json::object(), changed = true;
  }
  if (!changed) return {};
  return doc.dump(pretty ? 2 : -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string WithoutNullObjects(std::string out, bool binary) {
  if (!binary) {
    std::string fixed = out.find("null") == std::string::npos ? std::string() : ReplaceNullEntries(out, true);
    return fixed.empty() ? out : fixed;
  }
  // GLB: header (magic, version, length), the JSON chunk, then the BIN chunk.
  std::uint32_t json_length = 0;
  if (out.size() < 20) throw Error("glTF writer: GLB output too short");
  std::memcpy(&json_length, out.data() + 12, 4);
  if (json_length > out.size() - 20) throw Error("glTF writer: bad GLB JSON chunk");
  const std::string_view json_text(out.data() + 20, json_length);
  if (json_text.find("null") == std::string_view::npos) return out;
  std::string json = ReplaceNullEntries(json_text, false);
  if (json.empty()) return out;
  json.append((4 - json.size() % 4) % 4, ' ');
  const std::string rest = out.substr(20 + json_length);
  std::string glb = out.substr(0, 12);
  const auto new_length = static_cast<std::uint32_t>(json.size());
  glb.append(reinterpret_cast<const char*>(&new_length), 4);
  glb.append(out, 16, 4);  // "JSON"
  glb += json;
  glb += rest;
  const auto total = static_cast<std::uint32_t>(glb.size());
  std::memcpy(glb.data() + 8, &total, 4);
  return glb;
}

}  // namespace

std::string ExportGltf(const ImportedClip& imported, bool binary, std::vector<std::string>* warnings) {
  const Clip& clip = imported.clip;
  if (const std::string problem = clip.Validate(); !problem.empty()) throw Error("cannot export glTF: " + problem);
  const Skeleton& skeleton = *clip.skeleton;
  const int joints = skeleton.joint_count();

  tinygltf::Model model;
  std::vector<int> node_of_joint(joints);
  const bool onto_source = imported.source.gltf && static_cast<int>(imported.source.gltf_nodes.size()) == joints;
  if (onto_source) {
    // Keep meshes, skins, materials and images; replace the animations.
    model = imported.source.gltf->model;
    model.animations.clear();
    ClampIntegerBounds(model);
    node_of_joint = imported.source.gltf_nodes;
    if (binary && model.buffers.size() > 1 && warnings)
      warnings->push_back("source has several buffers; the animation is appended to the first");
  } else {
    model.asset.version = "2.0";
    model.asset.generator = "wavanim";
    tinygltf::Scene scene;
    scene.name = "wavanim";
    for (int j = 0; j < joints; ++j) {
      const Joint& joint = skeleton.joints[j];
      tinygltf::Node node;
      node.name = ValidUtf8(joint.name);
      const glm::quat r = joint.rest.rotation;
      node.translation = {joint.rest.translation.x, joint.rest.translation.y, joint.rest.translation.z};
      node.rotation = {r.x, r.y, r.z, r.w};
      if (joint.rest.scale != glm::vec3(1.0f)) node.scale = {joint.rest.scale.x, joint.rest.scale.y, joint.rest.scale.z};
      model.nodes.push_back(node);
      node_of_joint[j] = j;
      if (joint.parent < 0) scene.nodes.push_back(j);
      else model.nodes[joint.parent].children.push_back(j);
    }
    model.scenes.push_back(scene);
    model.defaultScene = 0;
    // A skin of every joint (no mesh, no inverse bind matrices: both are
    // optional), so that joints the clip does not animate are still joints to
    // a reader, ours included.
    tinygltf::Skin skin;
    skin.name = "wavanim";
    for (int j = 0; j < joints; ++j) skin.joints.push_back(j);
    model.skins.push_back(skin);
  }

  // Which joints get which channels: those the clip animates.
  std::vector<char> has_translation(joints, 0), has_rotation(joints, 0), has_scale(joints, 0);
  for (const Channel& ch : skeleton.channels) {
    has_translation[ch.joint] |= IsTranslation(ch.type);
    has_rotation[ch.joint] |= IsEuler(ch.type) || IsQuaternion(ch.type);
    has_scale[ch.joint] |= IsScale(ch.type);
  }
  // glTF keeps time only in its tracks: a clip with no channels still gets
  // one (the root's translation), so that its frames come back.
  if (skeleton.channels.empty() && joints > 0) has_translation[0] = 1;
  const int n = clip.frame_count;
  std::vector<std::vector<float>> translation(joints), rotation(joints), scale(joints);
  std::vector<TransformT<float>> local(joints);
  for (int f = 0; f < n; ++f) {
    ClipFrameLocalPose<float>(clip, f, local);
    for (int j = 0; j < joints; ++j) {
      if (has_translation[j])
        translation[j].insert(translation[j].end(), {local[j].translation.x, local[j].translation.y, local[j].translation.z});
      if (has_rotation[j]) {
        glm::quat q = local[j].rotation;
        if (f > 0) {  // hemisphere-continuous, so LINEAR (slerp) takes the short way as the clip does
          const float* p = &rotation[j][rotation[j].size() - 4];
          if (q.x * p[0] + q.y * p[1] + q.z * p[2] + q.w * p[3] < 0) q = -q;
        }
        rotation[j].insert(rotation[j].end(), {q.x, q.y, q.z, q.w});
      }
      if (has_scale[j]) scale[j].insert(scale[j].end(), {local[j].scale.x, local[j].scale.y, local[j].scale.z});
    }
  }
  std::vector<float> times(n);
  for (int f = 0; f < n; ++f) times[f] = static_cast<float>(f / clip.sample_rate);

  tinygltf::Animation animation;
  animation.name = imported.source.animation_name.empty() ? "wavanim" : ValidUtf8(imported.source.animation_name);
  const int input = AppendFloats(model, times, TINYGLTF_TYPE_SCALAR, true);
  auto add_channel = [&](int j, const std::vector<float>& data, int type, const char* path) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = AppendFloats(model, data, type, false);
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = node_of_joint[j];
    channel.target_path = path;
    animation.channels.push_back(channel);
  };
  for (int j = 0; j < joints; ++j) {
    if (has_translation[j]) add_channel(j, translation[j], TINYGLTF_TYPE_VEC3, "translation");
    if (has_rotation[j]) add_channel(j, rotation[j], TINYGLTF_TYPE_VEC4, "rotation");
    if (has_scale[j]) add_channel(j, scale[j], TINYGLTF_TYPE_VEC3, "scale");
  }
  if (!imported.events.empty()) {  // docs/formats.md#gltf-events
    tinygltf::Value::Array events;
    for (const AnnotatedEvent& e : imported.events) {
      tinygltf::Value::Object event;
      event["time"] = tinygltf::Value(e.time);
      event["name"] = tinygltf::Value(ValidUtf8(e.name));
      event["kind"] = tinygltf::Value(std::string(EventKindName(e.kind)));
      events.emplace_back(std::move(event));
    }
    tinygltf::Value::Object extras;
    extras["events"] = tinygltf::Value(std::move(events));
    animation.extras = tinygltf::Value(std::move(extras));
  }
  model.animations.push_back(animation);
  model.buffers[0].uri.clear();  // embedded (GLB binary chunk or data URI)

  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(&KeepImageAsIs, nullptr);
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(&model, stream, !binary, binary)) throw Error("glTF writer failed");
  return WithoutNullObjects(std::move(stream).str(), binary);
}

void ExportGltfFile(const ImportedClip& clip, const std::string& path, std::vector<std::string>* warnings) {
  const bool binary = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 || path.compare(path.size() - 4, 4, ".GLB") == 0);
  WriteFileAtomically(path, ExportGltf(clip, binary, warnings));
}

}  // namespace wavanim

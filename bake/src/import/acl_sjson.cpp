#include "wavanim/bake/import/acl_sjson.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "wavanim/base/error.h"
#include "wavanim/base/input_limits.h"
#include "wavanim/bake/sjson.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

namespace {

constexpr double kCentimetre = 0.01;

class AclReader {
 public:
  AclReader(const SjsonValue& root, const std::string& file, const ImportOptions& options)
      : root_(root), file_(file), options_(options) {}

  ImportedClip Read() {
    const SjsonValue& version = Require(root_, "version", SjsonValue::Type::kNumber, "the document");
    if (version.number != 1) Fail(version, "unsupported ACL clip version " + std::to_string(version.number) + " (expected 1)");
    const SjsonValue& clip = Require(root_, "clip", SjsonValue::Type::kObject, "the document");
    const SjsonValue& samples = Require(clip, "num_samples", SjsonValue::Type::kNumber, "clip");
    const SjsonValue& rate = Require(clip, "sample_rate", SjsonValue::Type::kNumber, "clip");
    if (samples.number < 1 || samples.number != std::floor(samples.number) || samples.number > 1e12)
      Fail(samples, "num_samples must be a positive integer");
    if (!(rate.number > 0)) Fail(rate, "sample_rate must be positive");
    if (const std::string problem = SampleRateProblem(rate.number); !problem.empty()) Fail(rate, problem);
    CheckFrameCount(static_cast<long long>(samples.number), 0, options_.limits, file_, std::to_string(samples.line));
    const int n = static_cast<int>(samples.number);

    ImportedClip result;
    result.source.format = SourceFormat::kAclSjson;
    result.source.path = file_;
    result.source.unit_in_metres = kCentimetre;
    result.source.unit_name = "cm";
    result.source.unit_reason = "ACL clips are in centimetres";
    if (const SjsonValue* name = clip.Find("name"); name && name->type == SjsonValue::Type::kString)
      result.source.animation_name = name->string;
    if (const SjsonValue* threshold = clip.Find("error_threshold"); threshold && threshold->type == SjsonValue::Type::kNumber)
      result.source.acl_error_threshold_cm = threshold->number;

    auto skeleton = std::make_shared<Skeleton>();
    const SjsonValue& bones = Require(root_, "bones", SjsonValue::Type::kArray, "the document");
    if (bones.size() == 0) Fail(bones, "no bones");
    if (bones.packed) Fail(bones, "a bone must be an object");
    CheckJointCount(static_cast<long long>(bones.size()), options_.limits, file_, std::to_string(bones.line));
    std::unordered_map<std::string, int> joint_of_name;  // hashed: linear in the bone count
    for (const SjsonValue& bone : bones.array) {
      if (bone.type != SjsonValue::Type::kObject) Fail(bone, "a bone must be an object");
      Joint joint;
      joint.name = Require(bone, "name", SjsonValue::Type::kString, "bone").string;
      if (joint.name.empty()) Fail(bone, "bone without a name");
      if (!joint_of_name.emplace(joint.name, skeleton->joint_count()).second) Fail(bone, "duplicate bone name '" + joint.name + "'");
      const std::string parent = Require(bone, "parent", SjsonValue::Type::kString, "bone").string;
      if (!parent.empty()) {
        const auto it = joint_of_name.find(parent);
        joint.parent = it != joint_of_name.end() && it->second < skeleton->joint_count() ? it->second : -1;
        if (joint.parent < 0) Fail(bone, "bone '" + joint.name + "': parent '" + parent + "' is not an earlier bone");
      }
      if (const SjsonValue* r = bone.Find("bind_rotation")) joint.rest.rotation = Quaternion(*r);
      if (const SjsonValue* t = bone.Find("bind_translation")) joint.rest.translation = Vector(*t, -1, kCentimetre);
      if (const SjsonValue* s = bone.Find("bind_scale")) joint.rest.scale = Vector(*s, -1, 1.0);
      double shell = 3.0;
      if (const SjsonValue* d = bone.Find("vertex_distance")) {
        if (d->type != SjsonValue::Type::kNumber || d->number < 0) Fail(*d, "vertex_distance must be a non-negative number");
        shell = d->number;
      }
      result.source.acl_vertex_distance_cm.push_back(shell);
      skeleton->joints.push_back(joint);
    }

    // Tracks: one per bone at most; channels in bone order (rotation, translation, scale).
    std::vector<const SjsonValue*> track_of(skeleton->joints.size(), nullptr);
    if (const SjsonValue* tracks = root_.Find("tracks")) {
      if (tracks->type != SjsonValue::Type::kArray) Fail(*tracks, "tracks must be an array");
      if (tracks->packed && tracks->size() > 0) Fail(*tracks, "a track must be an object");
      for (const SjsonValue& track : tracks->array) {
        if (track.type != SjsonValue::Type::kObject) Fail(track, "a track must be an object");
        const std::string& name = Require(track, "name", SjsonValue::Type::kString, "track").string;
        const auto it = joint_of_name.find(name);
        const int j = it != joint_of_name.end() ? it->second : -1;
        if (j < 0) Fail(track, "track for unknown bone '" + name + "'");
        if (track_of[j]) Fail(track, "second track for bone '" + name + "'");
        track_of[j] = &track;
      }
    }
    struct Part { int joint; const SjsonValue* samples; int base; int components; double scale; };
    std::vector<Part> parts;
    for (int j = 0; j < skeleton->joint_count(); ++j) {
      if (!track_of[j]) continue;
      const SjsonValue& track = *track_of[j];
      const struct { const char* key; ChannelType base; int components; double scale; } kinds[] = {
          {"rotations", ChannelType::kQuaternionX, 4, 1.0},
          {"translations", ChannelType::kTranslationX, 3, kCentimetre},
          {"scales", ChannelType::kScaleX, 3, 1.0}};
      for (const auto& kind : kinds) {
        const SjsonValue* s = track.Find(kind.key);
        if (!s) continue;
        if (s->type != SjsonValue::Type::kArray) Fail(*s, std::string(kind.key) + " must be an array");
        if (s->size() != static_cast<std::size_t>(n))
          Fail(*s, "'" + skeleton->joints[j].name + "' " + kind.key + ": " + std::to_string(s->size()) +
                       " samples, expected num_samples = " + std::to_string(n));
        parts.push_back({j, s, skeleton->channel_count(), kind.components, kind.scale});
        for (int c = 0; c < kind.components; ++c)
          skeleton->channels.push_back({j, static_cast<ChannelType>(static_cast<int>(kind.base) + c)});
      }
    }
    if (const std::string problem = skeleton->Finalize(); !problem.empty()) throw ImportError(file_, "", problem);

    Clip& out = result.clip;
    out.skeleton = skeleton;
    out.sample_rate = rate.number;
    CheckFrameCount(n, skeleton->channel_count(), options_.limits, file_, std::to_string(samples.line));
    out.Allocate(n);
    for (const Part& part : parts) {
      for (int f = 0; f < n; ++f) {
        const SjsonValue& v = *part.samples;  // element f of it
        if (part.components == 4) {
          glm::quat q = Quaternion(v, f);
          if (f > 0) {  // hemisphere-continuous: the same rotations, a smoother signal
            const double dot = q.x * out.channel(part.base)[f - 1] + q.y * out.channel(part.base + 1)[f - 1] +
                               q.z * out.channel(part.base + 2)[f - 1] + q.w * out.channel(part.base + 3)[f - 1];
            if (dot < 0) q = -q;
          }
          out.channel(part.base)[f] = q.x, out.channel(part.base + 1)[f] = q.y;
          out.channel(part.base + 2)[f] = q.z, out.channel(part.base + 3)[f] = q.w;
        } else {
          const glm::vec3 x = Vector(v, f, part.scale);
          for (int c = 0; c < 3; ++c) out.channel(part.base + c)[f] = x[c];
        }
      }
    }
    return result;
  }

 private:
  [[noreturn]] void Fail(const SjsonValue& at, const std::string& what) const {
    throw ImportError(file_, std::to_string(at.line), what);
  }

  const SjsonValue& Require(const SjsonValue& object, const char* key, SjsonValue::Type type, const char* where) const {
    const SjsonValue* v = object.Find(key);
    if (!v) Fail(object, std::string(where) + " has no '" + key + "'");
    if (v->type != type) Fail(*v, std::string("'") + key + "' has the wrong type");
    return *v;
  }

  // Element `index` of array `v` as `count` numbers; index -1: `v` itself.
  std::vector<double> Numbers(const SjsonValue& v, long long index, std::size_t count) const {
    const double* data = nullptr;
    const bool ok = index >= 0 ? v.ElementNumbers(static_cast<std::size_t>(index), count, &data) : v.Numbers(count, &data);
    if (!ok)
      throw ImportError(file_, std::to_string(index >= 0 ? v.ElementLine(static_cast<std::size_t>(index)) : v.line),
                        (index >= 0 ? "element " + std::to_string(index) + ": " : std::string()) + "expected an array of " +
                            std::to_string(count) + " numbers");
    return std::vector<double>(data, data + count);
  }

  glm::quat Quaternion(const SjsonValue& v, long long index = -1) const {
    auto q = Numbers(v, index, 4);  // [x, y, z, w]
    // Normalise without overflow: divide by the largest component first.
    const double largest = std::max({std::abs(q[0]), std::abs(q[1]), std::abs(q[2]), std::abs(q[3])});
    if (largest < 1e-30) Fail(v, "zero quaternion");
    for (double& c : q) c /= largest;
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (len * largest < 1e-6) Fail(v, "zero quaternion");
    return glm::quat(static_cast<float>(q[3] / len), static_cast<float>(q[0] / len), static_cast<float>(q[1] / len),
                     static_cast<float>(q[2] / len));
  }

  glm::vec3 Vector(const SjsonValue& v, long long index, double scale) const {
    const auto x = Numbers(v, index, 3);
    for (const double c : x)
      if (!(std::abs(c * scale) <= 3.0e38)) Fail(v, "value out of range");
    return glm::vec3(static_cast<float>(x[0] * scale), static_cast<float>(x[1] * scale), static_cast<float>(x[2] * scale));
  }

  const SjsonValue& root_;
  const std::string& file_;
  const ImportOptions& options_;
};

}  // namespace

ImportedClip ImportAclSjson(std::string_view text, const std::string& file_name, const ImportOptions& options) {
  const SjsonValue root = ParseSjson(text, file_name);
  return AclReader(root, file_name, options).Read();
}

ImportedClip ImportAclSjsonFile(const std::string& path, const ImportOptions& options) {
  return ImportAclSjson(ReadFileBytes(path, options.limits.max_file_bytes), path, options);
}

}  // namespace wavanim

#include "wavanim/pose_prior/mirror.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include "wavanim/base/error.h"
#include "wavanim/runtime/joint_name_index.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/rotation.h"

namespace wavanim {

namespace {

// The name with its side swapped (empty when it names no side), and whether
// `name` is the left one.
struct Swapped {
  std::string name;
  bool left = false;
};
Swapped SwappedSide(std::string_view name) {
  struct Affix { std::string_view left, right; };
  // Longest first, so that "Left" is not read as "L" + "eft".
  static constexpr std::array<Affix, 4> kPrefixes = {{{"Left", "Right"}, {"left", "right"}, {"L", "R"}, {"l", "r"}}};
  static constexpr std::array<Affix, 4> kSuffixes = {{{"_L", "_R"}, {"_l", "_r"}, {".L", ".R"}, {".l", ".r"}}};
  for (const Affix& a : kPrefixes) {
    if (name.size() > a.left.size() && name.starts_with(a.left)) return {std::string(a.right) + std::string(name.substr(a.left.size())), true};
    if (name.size() > a.right.size() && name.starts_with(a.right)) return {std::string(a.left) + std::string(name.substr(a.right.size())), false};
  }
  for (const Affix& a : kSuffixes) {
    if (name.size() > a.left.size() && name.ends_with(a.left)) return {std::string(name.substr(0, name.size() - a.left.size())) + std::string(a.right), true};
    if (name.size() > a.right.size() && name.ends_with(a.right)) return {std::string(name.substr(0, name.size() - a.right.size())) + std::string(a.left), false};
  }
  return {};
}

// S v = v - 2 (v.a) a: a direction reflected in the plane through the origin.
glm::dvec3 ReflectVector(const glm::dvec3& v, const glm::dvec3& normal) { return v - 2.0 * glm::dot(v, normal) * normal; }

glm::dquat MirrorRotation(const glm::dquat& q, const glm::dvec3& normal) {
  const glm::dvec3 sv = ReflectVector(glm::dvec3(q.x, q.y, q.z), normal);
  return glm::dquat(q.w, -sv.x, -sv.y, -sv.z);
}

glm::dvec3 MirrorPoint(const glm::dvec3& p, const SkeletonMirror& m) { return m.centre + ReflectVector(p - m.centre, m.normal); }

}  // namespace

SkeletonMirror FindSkeletonMirror(const Skeleton& s, double tolerance) {
  SkeletonMirror m;
  const int n = s.joint_count();
  if (n == 0) throw Error("mirror: the skeleton has no joints");
  for (const Channel& c : s.channels)
    if (IsQuaternion(c.type) || IsScale(c.type))
      throw Error("mirror: joint '" + s.joints[c.joint].name + "' has a " + std::string(ChannelTypeName(c.type)) + " channel (Euler and translation channels only)");
  for (const Joint& j : s.joints)
    if (glm::any(glm::greaterThan(glm::abs(j.rest.scale - glm::vec3(1.0f)), glm::vec3(1e-6f))))
      throw Error("mirror: joint '" + j.name + "' has a rest scale other than 1");
  m.partner.resize(static_cast<std::size_t>(n));
  std::vector<bool> left(static_cast<std::size_t>(n), false);
  int pairs = 0;
  const JointNameIndex names(s);
  for (int j = 0; j < n; ++j) {
    const Swapped other = SwappedSide(s.joints[j].name);
    const int k = other.name.empty() ? -1 : names.Find(other.name);
    m.partner[j] = k >= 0 ? k : j;
    left[j] = other.left;
    pairs += k >= 0;
  }
  if (pairs == 0) throw Error("mirror: no left/right joint pairs by name");
  for (int j = 0; j < n; ++j) {
    if (m.partner[m.partner[j]] != j) throw Error("mirror: '" + s.joints[j].name + "' and its partner do not pair with each other");
    const int p = s.joints[j].parent, q = s.joints[m.partner[j]].parent;
    if ((p < 0) != (q < 0) || (p >= 0 && m.partner[p] != q))
      throw Error("mirror: the parents of '" + s.joints[j].name + "' and '" + s.joints[m.partner[j]].name + "' are not partners");
  }

  // The rest pose: every Euler channel 0, translations at rest.
  std::vector<TransformT<double>> local(static_cast<std::size_t>(n)), model(static_cast<std::size_t>(n));
  RestLocalPose<double>(s, local);
  LocalToModelTransforms<double>(s, local, model);
  glm::dvec3 lateral(0.0);
  for (int j = 0; j < n; ++j)
    if (m.partner[j] > j) {
      const glm::dvec3 d = model[j].translation - model[m.partner[j]].translation;
      lateral += left[j] ? d : -d;
    }
  if (glm::length(lateral) < 1e-9) throw Error("mirror: the left/right joints coincide in the rest pose (no lateral direction)");
  m.normal = glm::normalize(lateral);
  m.centre = model[0].translation;

  double longest = 0.0;
  for (int j = 1; j < n; ++j) longest = std::max(longest, glm::length(glm::dvec3(s.joints[j].rest.translation)));
  for (const EndSite& e : s.end_sites) longest = std::max(longest, glm::length(glm::dvec3(e.offset)));
  for (int j = 0; j < n; ++j) {
    const int k = m.partner[j];
    const double miss = glm::length(MirrorPoint(model[j].translation, m) - model[k].translation);
    if (miss > tolerance * longest)
      throw Error("mirror: the rest pose is not symmetric: '" + s.joints[j].name + "' mirrored lands " + std::to_string(miss) + " from '" + s.joints[k].name + "'");
    if (std::abs(glm::dot(MirrorRotation(model[j].rotation, m.normal), model[k].rotation)) < 1.0 - 1e-4)
      throw Error("mirror: the rest rotations of '" + s.joints[j].name + "' and '" + s.joints[k].name + "' are not mirror images");
  }
  return m;
}

Clip MirrorClip(const Clip& clip, const SkeletonMirror& m) {
  const Skeleton& s = *clip.skeleton;
  const int n = s.joint_count();
  Clip out;
  out.skeleton = clip.skeleton;
  out.sample_rate = clip.sample_rate;
  out.Allocate(clip.frame_count);
  std::vector<TransformT<double>> local(static_cast<std::size_t>(n)), model(static_cast<std::size_t>(n));
  std::vector<glm::dquat> rotation(static_cast<std::size_t>(n));
  std::vector<glm::dvec3> position(static_cast<std::size_t>(n));
  std::vector<glm::dvec3> previous(static_cast<std::size_t>(n), glm::dvec3(0.0));  // last frame's Euler angles per joint
  for (int f = 0; f < clip.frame_count; ++f) {
    ComputeLocalPose<double>(s, clip.frame_samples(f), static_cast<std::size_t>(clip.frame_count), local);
    LocalToModelTransforms<double>(s, local, model);
    for (int j = 0; j < n; ++j) {
      rotation[m.partner[j]] = MirrorRotation(model[j].rotation, m.normal);
      position[m.partner[j]] = MirrorPoint(model[j].translation, m);
    }
    for (int j = 0; j < n; ++j) {
      const Joint& joint = s.joints[j];
      const JointChannelIndices& idx = s.joint_channels(j);
      const glm::dquat parent_inverse = joint.parent >= 0 ? glm::conjugate(rotation[joint.parent]) : glm::dquat(1.0, 0.0, 0.0, 0.0);
      const glm::dvec3 offset = joint.parent >= 0 ? parent_inverse * (position[j] - position[joint.parent]) : position[j];
      for (int a = 0; a < 3; ++a)
        if (const int c = idx[static_cast<int>(ChannelType::kTranslationX) + a]; c >= 0) out.channel(c)[f] = static_cast<float>(offset[a]);
      if (!s.HasEulerRotation(j)) continue;
      const glm::dquat inner = glm::conjugate(glm::dquat(joint.pre_rotation)) * parent_inverse * rotation[j] * glm::conjugate(glm::dquat(joint.post_rotation));
      previous[j] = QuatToEulerNear<double>(joint.rotation_order, glm::normalize(inner), previous[j]);
      for (int a = 0; a < 3; ++a)
        if (const int c = idx[static_cast<int>(ChannelType::kEulerX) + a]; c >= 0) out.channel(c)[f] = static_cast<float>(previous[j][a]);
    }
  }
  return out;
}

}  // namespace wavanim

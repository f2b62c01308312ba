#include "wavanim/bake/retarget.h"

#include <algorithm>
#include <unordered_map>
#include <array>
#include <cmath>
#include <cctype>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wavanim/base/error.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/rotation.h"

namespace wavanim {

namespace {

// Humanoid roles and their joint names in each naming convention ("" = the
// convention has no such joint; "a|b": either name). Sided roles list the
// left joint; the right one is the same name with "left" or a leading "l"
// made "right" or "r". A role is defined by what the joint's rotation moves,
// so that joints of two conventions with the same role turn the same part of
// the body: the Daz `hip` turns the pelvis and the lower back up to `abdomen`
// (ASF root and lowerback), `abdomen` the segment up to `chest` (ASF
// upperback), `chest` the rib cage and the base of the neck (ASF thorax and
// lowerneck), Daz `lHand` both the ASF wrist twist and the hand. The Daz
// collars are not followed: on the trials in both CMU folders the shoulders
// land 9-10 cm from the AMC's with them, 1.5 cm without. docs/retarget.md#roles.
enum Role : int {
  kHips, kLowerBack, kUpperBack, kThorax, kLowerNeck, kUpperNeck, kHead,
  kHipJoint, kThigh, kShin, kFoot, kToes, kClavicle, kUpperArm, kForeArm, kWrist, kHand, kFingers, kThumb,
  kRoleCount
};
constexpr int kFirstSidedRole = kHipJoint;

struct Convention {
  std::string_view name;
  std::array<std::string_view, kRoleCount> joints;  // lower case; the left joint of a sided role
};

// clang-format off
constexpr std::array<Convention, 4> kConventions = {{
  {"cmu-asf", {"root|hip", "lowerback", "upperback", "thorax", "lowerneck", "upperneck", "head",
               "lhipjoint", "lfemur", "ltibia", "lfoot", "ltoes", "lclavicle", "lhumerus", "lradius", "lwrist", "lhand", "lfingers", "lthumb"}},
  {"motionbuilder", {"hips", "lowerback|tospine", "spine", "spine1", "neck", "neck1", "head",
               "lhipjoint", "leftupleg", "leftleg", "leftfoot", "lefttoebase", "leftshoulder", "leftarm", "leftforearm", "lefthand", "leftfingerbase", "lefthandindex1", "lthumb"}},
  {"daz", {"hip", "hip", "abdomen", "chest", "chest", "neck", "head",
               "lbuttock", "lthigh", "lshin", "lfoot", "", "", "lshldr", "lforearm", "lhand", "lhand", "lmid1", "lthumb1"}},
  {"mixamo", {"hips", "spine", "spine1", "spine2", "neck", "neck", "head",
               "", "leftupleg", "leftleg", "leftfoot", "lefttoebase", "leftshoulder", "leftarm", "leftforearm", "lefthand", "lefthand", "lefthandmiddle1", "lefthandthumb1"}},
}};
// clang-format on

// Lower case, without a "namespace:" prefix (Mixamo's "mixamorig:").
std::string NormalName(std::string_view name) {
  if (const std::size_t colon = name.rfind(':'); colon != std::string_view::npos) name = name.substr(colon + 1);
  std::string out(name);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Per role and side (0 left, 1 right): the joint index in `s`, or -1.
using RoleJoints = std::array<std::array<int, 2>, kRoleCount>;

// A skeleton's joints by normal name (the first joint of each), built once:
// lookups by name stay O(1) whatever the joint count.
class NormalNames {
 public:
  explicit NormalNames(const Skeleton& s) {
    for (int j = 0; j < s.joint_count(); ++j) index_.emplace(NormalName(s.joints[j].name), j);
  }
  int Find(const std::string& normal) const {
    const auto it = index_.find(normal);
    return it == index_.end() ? -1 : it->second;
  }
  // The first of the '|'-separated `names` present.
  int FindAny(std::string_view names) const {
    for (std::size_t begin = 0; begin <= names.size();) {
      const std::size_t end = std::min(names.find('|', begin), names.size());
      if (const int j = Find(std::string(names.substr(begin, end - begin))); j >= 0) return j;
      begin = end + 1;
    }
    return -1;
  }

 private:
  std::unordered_map<std::string, int> index_;
};

// The convention that names the most joints of `s`, and its role joints.
struct NamedRoles {
  RoleJoints joints{};
  std::string_view convention;
};
NamedRoles FindNamedRoles(const Skeleton& skeleton) {
  const NormalNames s(skeleton);
  NamedRoles best;
  int best_count = -1;
  for (const Convention& c : kConventions) {
    RoleJoints roles{};
    for (int r = 0; r < kRoleCount; ++r) {
      roles[r] = {-1, -1};
      if (c.joints[r].empty()) continue;
      const std::string left(c.joints[r]);
      if (r < kFirstSidedRole) {
        roles[r][0] = s.FindAny(left);
      } else {
        roles[r][0] = s.Find(left);
        roles[r][1] = s.Find(left.starts_with("left") ? "right" + left.substr(4) : "r" + left.substr(1));
      }
    }
    // Distinct joints, so a convention naming one joint for two roles (the
    // Mixamo neck) does not outscore one that tells them apart.
    std::vector<int> found;
    for (const auto& sides : roles)
      for (const int j : sides)
        if (j >= 0) found.push_back(j);
    std::sort(found.begin(), found.end());
    const int count = static_cast<int>(std::unique(found.begin(), found.end()) - found.begin());
    if (count > best_count) best = {roles, c.name}, best_count = count;
  }
  return best;
}

// Model-space transforms at the rest pose (local_pose.h RestLocalPose).
std::vector<TransformT<double>> RestModelPose(const Skeleton& s) {
  std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count())), model(local.size());
  RestLocalPose<double>(s, local);
  LocalToModelTransforms<double>(s, local, model);
  return model;
}

// Model-space transforms at one frame of a clip.
std::vector<TransformT<double>> FrameModelPose(const Clip& clip, int frame) {
  std::vector<TransformT<double>> local(static_cast<std::size_t>(clip.skeleton->joint_count())), model(local.size());
  ClipFrameLocalPose<double>(clip, frame, local);
  LocalToModelTransforms<double>(*clip.skeleton, local, model);
  return model;
}

// How a pose stands, as three cosines: the spine (hips to the highest spine
// or head joint named) with +Y, the legs (thigh to foot) with -Y, and on the
// floor the upper arms' left (left minus right) with the thighs'. Unknown
// (nullopt) when the names give no hips, head or neck, thighs, feet or upper arms.
struct Stance {
  double spine = 0.0, legs = 0.0, sides = 0.0;
  bool Upright() const { return spine > kUprightCosine && legs > kUprightCosine && sides > kUprightCosine; }
  double Score() const { return spine + legs + sides; }
  static constexpr double kUprightCosine = 0.85;  // within about 30 degrees
};
std::optional<Stance> MeasureStance(const RoleJoints& roles, const std::vector<TransformT<double>>& pose) {
  int top = -1;
  for (const int role : {kHead, kUpperNeck, kLowerNeck, kThorax})
    if (top < 0) top = roles[role][0];
  const int hips = roles[kHips][0];
  for (const int role : {kThigh, kFoot, kUpperArm})
    if (roles[role][0] < 0 || roles[role][1] < 0) return std::nullopt;
  if (top < 0 || hips < 0) return std::nullopt;
  auto at = [&](int role, int side) { return pose[roles[role][side]].translation; };
  auto cosine = [](glm::dvec3 a, glm::dvec3 b) {
    const double n = glm::length(a) * glm::length(b);
    return n > 0.0 ? glm::dot(a, b) / n : -1.0;
  };
  const glm::dvec3 up(0.0, 1.0, 0.0), floor(1.0, 0.0, 1.0);
  Stance stance;
  stance.spine = cosine(pose[top].translation - pose[hips].translation, up);
  stance.legs = std::min(cosine(at(kFoot, 0) - at(kThigh, 0), -up), cosine(at(kFoot, 1) - at(kThigh, 1), -up));
  stance.sides = cosine((at(kUpperArm, 0) - at(kUpperArm, 1)) * floor, (at(kThigh, 0) - at(kThigh, 1)) * floor);
  return stance;
}

// One side of a retarget: the skeleton, its role joints and its reference
// pose (model space: the target's rest pose, the source's reference), computed once.
struct Body {
  const Skeleton& skeleton;
  RoleJoints roles;
  std::vector<TransformT<double>> pose;
  glm::dvec3 Position(int role, int side) const { return pose[roles[role][side]].translation; }
};

// The angle of a body's left direction in its reference pose (the upper
// arms' and the thighs' left minus right, on the floor) from +X, about -Y.
double Heading(const Body& b) {
  const glm::dvec3 left = b.Position(kUpperArm, 0) - b.Position(kUpperArm, 1) + b.Position(kThigh, 0) - b.Position(kThigh, 1);
  if (!(std::hypot(left.x, left.z) > 1e-9))
    throw Error("retarget: skeleton '" + b.skeleton.joints[0].name + "' has no horizontal left/right direction at rest (is it Y-up?)");
  return std::atan2(left.z, left.x);
}

// G in the header's equations: the turn about the up axis (model +Y, every
// importer's convention) that takes the source's left direction at rest onto
// the target's (a turn by a about +Y takes the angle h to h - a).
glm::dquat FacingChange(const Body& source, const Body& target) {
  return glm::angleAxis(Heading(source) - Heading(target), glm::dvec3(0.0, 1.0, 0.0));
}

// The shortest rotation taking direction a onto direction b (both nonzero).
glm::dquat RotationBetween(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 u = glm::normalize(a), v = glm::normalize(b);
  const double c = glm::dot(u, v);
  if (c < -1.0 + 1e-12) {  // opposite: half a turn about any axis orthogonal to u
    const glm::dvec3 axis = std::abs(u.x) < 0.9 ? glm::cross(u, glm::dvec3(1, 0, 0)) : glm::cross(u, glm::dvec3(0, 1, 0));
    return glm::angleAxis(glm::pi<double>(), glm::normalize(axis));
  }
  const glm::dvec3 axis = glm::cross(u, v);
  return glm::normalize(glm::dquat(1.0 + c, axis.x, axis.y, axis.z));
}

// Height of the hips above the lowest leg joint (along +Y) in the reference pose: the scale of root motion.
double HipHeight(const Body& b) {
  const double hips = b.Position(kHips, 0).y;
  double lowest = hips;
  for (const int role : {kThigh, kShin, kFoot, kToes})
    for (const int j : b.roles[role])
      if (j >= 0) lowest = std::min(lowest, b.pose[j].translation.y);
  return hips - lowest;
}

// The child whose direction is target joint j's bone: its first child that
// follows a source joint (-1 if none).
int BoneChild(const Skeleton& d, const RetargetMap& map, int j) {
  for (int c = j + 1; c < d.joint_count(); ++c)
    if (d.joints[c].parent == j && map.source_of[c] >= 0) return c;
  return -1;
}

}  // namespace

namespace {

// The roles of both skeletons under one map: `b` as found by name, then a
// role that one side's names do not give taken from the other side through
// the map (the target joint that follows the source's hips is the target's
// hips), so a hand-made pairing (--map) also works for names no convention
// knows.
struct BodyRoles {
  RoleJoints source, target;
};
BodyRoles CompleteRoles(BodyRoles b, const Skeleton& target, const RetargetMap& map) {
  for (int r = 0; r < kRoleCount; ++r)
    for (int side = 0; side < 2; ++side) {
      int& t = b.target[r][side];
      int& s = b.source[r][side];
      if (t < 0 && s >= 0)
        for (int j = 0; j < target.joint_count() && t < 0; ++j)
          if (map.source_of[j] == s) t = j;
      if (s < 0 && t >= 0) s = map.source_of[t];
    }
  return b;
}

// Hips, both thighs and both upper arms in both skeletons, the target's
// following the source's: what the facing, the root scale and the rest of the
// retarget stand on. Throws naming what is missing.
void RequireBody(const Skeleton& source, const Skeleton& target, const RetargetMap& map, const BodyRoles& b) {
  auto require = [&](int role, int side, const char* what) {
    const int t = b.target[role][side];
    if (t < 0)
      throw Error(std::string("retarget: the target skeleton (root '") + target.joints[0].name + "') has no joint named as the " + what +
                  " in the CMU ASF, Motionbuilder, Daz or Mixamo conventions (pair it with --map)");
    if (map.source_of[t] < 0 || b.source[role][side] < 0)
      throw Error(std::string("retarget: the source skeleton (root '") + source.joints[0].name + "') has no " + what + " to follow (target joint '" +
                  target.joints[t].name + "')");
  };
  require(kHips, 0, "hips");
  for (int side = 0; side < 2; ++side) {
    require(kThigh, side, side ? "right thigh" : "left thigh");
    require(kUpperArm, side, side ? "right upper arm" : "left upper arm");
  }
}

}  // namespace

std::array<int, 2> FindHumanoidBone(const Skeleton& skeleton, HumanoidBone bone) {
  static constexpr std::array<Role, 8> kRoleOf = {kHips, kHead, kUpperArm, kForeArm, kWrist, kThigh, kShin, kFoot};
  const RoleJoints roles = FindNamedRoles(skeleton).joints;
  const std::array<int, 2> sides = roles[kRoleOf[static_cast<int>(bone)]];
  return sides[1] < 0 && bone <= HumanoidBone::kHead ? std::array<int, 2>{sides[0], sides[0]} : sides;
}

RetargetMap FindRetargetMap(const Skeleton& source, const Skeleton& target, const std::vector<std::pair<std::string, std::string>>& pairs) {
  const NamedRoles source_roles = FindNamedRoles(source), target_roles = FindNamedRoles(target);
  const RoleJoints& sr = source_roles.joints;
  const RoleJoints& tr = target_roles.joints;
  RetargetMap map;
  map.source_convention = source_roles.convention;
  map.target_convention = target_roles.convention;
  map.source_of.assign(static_cast<std::size_t>(target.joint_count()), -1);
  for (int r = 0; r < kRoleCount; ++r)
    for (int side = 0; side < 2; ++side)
      if (tr[r][side] >= 0 && sr[r][side] >= 0) map.source_of[tr[r][side]] = sr[r][side];
  // Joints no role names: by equal name (fingers, props, a second spine bone).
  const NormalNames source_names(source);
  for (int j = 0; j < target.joint_count(); ++j)
    if (map.source_of[j] < 0) map.source_of[j] = source_names.Find(NormalName(target.joints[j].name));
  for (const auto& [target_name, source_name] : pairs) {
    const int t = target.FindJoint(target_name);
    if (t < 0) throw Error("retarget: the target skeleton has no joint '" + target_name + "'");
    const int s = source_name.empty() ? -1 : source.FindJoint(source_name);
    if (!source_name.empty() && s < 0) throw Error("retarget: the source skeleton has no joint '" + source_name + "'");
    map.source_of[t] = s;
  }
  RequireBody(source, target, map, CompleteRoles({sr, tr}, target, map));
  for (const int s : map.source_of) map.mapped += s >= 0;
  return map;
}

Clip RetargetClip(const Clip& source, std::shared_ptr<const Skeleton> target_ptr, const RetargetMap& map, const RetargetOptions& options) {
  const Skeleton& s = *source.skeleton;
  const Skeleton& d = *target_ptr;
  if (static_cast<int>(map.source_of.size()) != d.joint_count()) throw Error("retarget: the map is for another target skeleton");
  for (const int j : map.source_of)
    if (j < -1 || j >= s.joint_count()) throw Error("retarget: the map names a joint the source skeleton does not have");
  if (options.reference_frame < RetargetOptions::kRestPose || options.reference_frame >= source.frame_count)
    throw Error("retarget: reference frame " + std::to_string(options.reference_frame) + " is not in the clip (" + std::to_string(source.frame_count) + " frames)");

  const BodyRoles roles = CompleteRoles({FindNamedRoles(s).joints, FindNamedRoles(d).joints}, d, map);
  RequireBody(s, d, map, roles);
  const int reference = options.reference_frame == RetargetOptions::kAutomatic ? ChooseReferenceFrame(source) : options.reference_frame;
  const Body source_rest{s, roles.source, RestModelPose(s)};
  const Body source_body{s, roles.source, reference >= 0 ? FrameModelPose(source, reference) : source_rest.pose};
  const Body target_body{d, roles.target, RestModelPose(d)};
  const glm::dquat g = FacingChange(source_body, target_body);
  const glm::dquat g_inverse = glm::conjugate(g);
  // The hip heights of like poses: the rest poses, unless the source's legs
  // do not stand at rest (then its reference frame's, knees as they are).
  const std::optional<Stance> rest_stance = MeasureStance(source_rest.roles, source_rest.pose);
  const bool rest_legs_stand = !rest_stance || rest_stance->legs > Stance::kUprightCosine;
  const double height_s = HipHeight(rest_legs_stand ? source_rest : source_body), height_d = HipHeight(target_body);
  if (!(height_s > 0.0) || !(height_d > 0.0)) throw Error("retarget: the hips are not above the legs at rest (are both skeletons Y-up?)");
  const double scale = height_d / height_s;
  const int root_s = roles.source[kHips][0], root_d = roles.target[kHips][0];

  const int ns = s.joint_count(), nd = d.joint_count();
  std::vector<TransformT<double>> local_s(static_cast<std::size_t>(ns)), model_s = source_body.pose;
  // The source's reference rotations, inverted (model_s holds the reference pose until the frame loop).
  std::vector<glm::dquat> reference_inverse(static_cast<std::size_t>(ns));
  for (int j = 0; j < ns; ++j) reference_inverse[j] = glm::conjugate(model_s[j].rotation);
  const std::vector<TransformT<double>>& rest_d = target_body.pose;

  // Rest-pose correction A_j: the two skeletons' reference poses need not
  // agree (CMU ASF legs rest 20 degrees apart, the Daz T-pose's hang
  // straight), so each mapped joint's rest rotation is first turned so that
  // its bone -- towards its first child that follows a source joint (for a
  // spine joint the next spine joint, not a clavicle) -- points as the
  // source's does in the reference pose. Zero-length bones (Motionbuilder's
  // Neck at Spine1, or two target joints following one source joint) and
  // leaves keep A = I.
  std::vector<glm::dquat> correction(static_cast<std::size_t>(nd), glm::dquat(1.0, 0.0, 0.0, 0.0));
  for (int c = 0; c < nd; ++c) {
    const int j = d.joints[c].parent;
    if (j < 0 || map.source_of[j] < 0 || map.source_of[c] < 0) continue;
    if (c != BoneChild(d, map, j)) continue;
    const glm::dvec3 bone_d = rest_d[c].translation - rest_d[j].translation;
    const glm::dvec3 bone_s = g * (model_s[map.source_of[c]].translation - model_s[map.source_of[j]].translation);
    const double longest = std::max(glm::length(bone_d), glm::length(bone_s));
    if (glm::length(bone_d) < 1e-3 * longest || glm::length(bone_s) < 1e-3 * longest || longest <= 0.0) continue;
    correction[j] = RotationBetween(bone_d, bone_s);
  }

  Clip out;
  out.skeleton = std::move(target_ptr);
  out.sample_rate = source.sample_rate;
  out.Allocate(source.frame_count);
  std::vector<glm::dquat> world(static_cast<std::size_t>(nd));
  std::vector<glm::dvec3> previous(static_cast<std::size_t>(nd), glm::dvec3(0.0));  // last frame's Euler angles
  std::vector<glm::dquat> previous_quaternion(static_cast<std::size_t>(nd), glm::dquat(1.0, 0.0, 0.0, 0.0));
  std::vector<float> values(static_cast<std::size_t>(d.channel_count()));
  std::vector<TransformT<double>> rest_local_d(static_cast<std::size_t>(nd));  // what an unmapped joint keeps
  RestLocalPose<double>(d, rest_local_d);
  for (int f = 0; f < source.frame_count; ++f) {
    ClipFrameLocalPose<double>(source, f, local_s);
    LocalToModelTransforms<double>(s, local_s, model_s);
    for (int j = 0; j < nd; ++j) {
      const Joint& joint = d.joints[j];
      const JointChannelIndices& idx = d.joint_channels(j);
      const glm::dquat parent = joint.parent >= 0 ? world[joint.parent] : glm::dquat(1.0, 0.0, 0.0, 0.0);
      for (int a = 0; a < 3; ++a) {
        if (const int c = idx[static_cast<int>(ChannelType::kTranslationX) + a]; c >= 0) values[c] = joint.rest.translation[a];
        if (const int c = idx[static_cast<int>(ChannelType::kScaleX) + a]; c >= 0) values[c] = joint.rest.scale[a];
      }
      glm::dquat local = rest_local_d[j].rotation;
      if (const int sj = map.source_of[j]; sj >= 0) {
        const glm::dquat change = model_s[sj].rotation * reference_inverse[sj];
        const glm::dquat wanted = g * change * g_inverse * correction[j] * rest_d[j].rotation;
        const glm::dquat wanted_local = glm::normalize(glm::conjugate(parent) * wanted);
        if (d.HasEulerRotation(j)) {
          const glm::dquat inner = glm::conjugate(glm::dquat(joint.pre_rotation)) * wanted_local * glm::conjugate(glm::dquat(joint.post_rotation));
          glm::dvec3 angles = QuatToEulerNear<double>(joint.rotation_order, glm::normalize(inner), previous[j]);
          for (int a = 0; a < 3; ++a)
            if (idx[static_cast<int>(ChannelType::kEulerX) + a] < 0) angles[a] = 0.0;  // a DOF the joint does not have
          previous[j] = angles;
          for (int a = 0; a < 3; ++a)
            if (const int c = idx[static_cast<int>(ChannelType::kEulerX) + a]; c >= 0) values[c] = static_cast<float>(angles[a]);
          local = glm::dquat(joint.pre_rotation) * EulerToQuat<double>(joint.rotation_order, angles) * glm::dquat(joint.post_rotation);
        } else if (d.HasQuaternionRotation(j)) {
          local = wanted_local;
        }
      }
      if (d.HasQuaternionRotation(j)) {
        // The hemisphere of the previous frame's, so the tracks stay continuous.
        if (glm::dot(local, previous_quaternion[j]) < 0.0) local = -local;
        previous_quaternion[j] = local;
        const double q[4] = {local.x, local.y, local.z, local.w};
        for (int a = 0; a < 4; ++a) values[idx[static_cast<int>(ChannelType::kQuaternionX) + a]] = static_cast<float>(q[a]);
      }
      world[j] = parent * local;
    }
    // The hips' translation channels (a root's): the source hips' position,
    // turned into the target's frame and scaled by the hip heights about the
    // origin, so that a floor at the origin stays the floor.
    if (d.joints[root_d].parent < 0) {
      const glm::dvec3 p = scale * (g * model_s[root_s].translation);
      const JointChannelIndices& idx = d.joint_channels(root_d);
      for (int a = 0; a < 3; ++a)
        if (const int c = idx[static_cast<int>(ChannelType::kTranslationX) + a]; c >= 0) values[c] = static_cast<float>(p[a]);
    }
    for (int c = 0; c < d.channel_count(); ++c) out.channel(c)[f] = values[c];
  }
  return out;
}

int ChooseReferenceFrame(const Clip& source) {
  const RoleJoints roles = FindNamedRoles(*source.skeleton).joints;
  const std::optional<Stance> rest = MeasureStance(roles, RestModelPose(*source.skeleton));
  if (!rest || rest->Upright() || source.frame_count == 0) return -1;
  int best = -1;
  double best_score = rest->Score();
  for (int f = 0; f < source.frame_count; ++f)
    if (const double score = MeasureStance(roles, FrameModelPose(source, f))->Score(); score > best_score) best = f, best_score = score;
  return best;
}

std::vector<bool> MeasuredJoints(const RetargetMap& map, const Skeleton& target) {
  if (map.source_of.size() != target.joints.size()) throw Error("MeasuredJoints: the map is not of this skeleton");
  std::vector<bool> measured(target.joints.size(), false);
  for (std::size_t j = 0; j < measured.size(); ++j) {
    const int source = map.source_of[j];
    if (source < 0) continue;
    bool shared = false;
    for (int a = target.joints[j].parent; a >= 0 && !shared; a = target.joints[static_cast<std::size_t>(a)].parent)
      shared = map.source_of[static_cast<std::size_t>(a)] == source;
    measured[j] = !shared;
  }
  return measured;
}

}  // namespace wavanim

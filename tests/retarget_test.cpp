// Retargeting (docs/retarget.md): joints paired by role across naming
// conventions, bone directions carried over between skeletons of other
// proportions, rest poses, rotation orders and ASF axis frames, root motion
// scaled by the hip heights, and refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "wavanim/base/error.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/ik/fk_jacobian.h"

namespace wavanim {
namespace {

// The synthetic walk's Motionbuilder names -> CMU ASF names.
const std::map<std::string, std::string> kAsfNames = {
    {"Hips", "root"},         {"LowerBack", "lowerback"}, {"Spine", "upperback"},      {"Spine1", "thorax"},
    {"Neck", "lowerneck"},    {"Neck1", "upperneck"},     {"Head", "head"},            {"LHipJoint", "lhipjoint"},
    {"LeftUpLeg", "lfemur"},  {"LeftLeg", "ltibia"},      {"LeftFoot", "lfoot"},       {"LeftToeBase", "ltoes"},
    {"LeftShoulder", "lclavicle"}, {"LeftArm", "lhumerus"}, {"LeftForeArm", "lradius"}, {"LeftHand", "lwrist"},
    {"LeftFingerBase", "lhand"}, {"LeftHandIndex1", "lfingers"}, {"LThumb", "lthumb"}, {"RHipJoint", "rhipjoint"},
    {"RightUpLeg", "rfemur"}, {"RightLeg", "rtibia"},     {"RightFoot", "rfoot"},      {"RightToeBase", "rtoes"},
    {"RightShoulder", "rclavicle"}, {"RightArm", "rhumerus"}, {"RightForeArm", "rradius"}, {"RightHand", "rwrist"},
    {"RightFingerBase", "rhand"}, {"RightHandIndex1", "rfingers"}, {"RThumb", "rthumb"},
};

// Another body for the walk: ASF names, every bone 1.2 times as long, XYZ
// Euler order inside an ASF-style axis frame per joint (local = C M C^-1),
// and a rest pose with the upper arms 40 degrees down (an A-pose) where the
// walk's rests in a T-pose.
std::shared_ptr<const Skeleton> OtherBody(const Skeleton& walk) {
  auto s = std::make_shared<Skeleton>(walk);
  for (int j = 0; j < s->joint_count(); ++j) {
    Joint& joint = s->joints[j];
    joint.name = kAsfNames.at(joint.name);
    joint.rest.translation *= 1.2f;
    joint.rotation_order = RotationOrder::XYZ;
    const glm::quat c = glm::angleAxis(0.3f + 0.1f * static_cast<float>(j), glm::normalize(glm::vec3(1.0f, 2.0f, 0.5f + 0.1f * j)));
    joint.pre_rotation = c;
    joint.post_rotation = glm::conjugate(c);
  }
  for (const char* elbow : {"lradius", "rradius"}) {
    glm::vec3& t = s->joints[s->FindJoint(elbow)].rest.translation;
    t = glm::length(t) * glm::vec3(t.x > 0 ? std::cos(0.7f) : -std::cos(0.7f), -std::sin(0.7f), 0.0f);
  }
  EXPECT_EQ(s->Finalize(), "");
  return s;
}

TEST(Retarget, PairsJointsByRoleAcrossNamingConventions) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 2});
  const Skeleton& mb = *walk.clip.skeleton;
  const auto asf = OtherBody(mb);
  const RetargetMap map = FindRetargetMap(mb, *asf);
  EXPECT_EQ(map.mapped, asf->joint_count());
  EXPECT_EQ(map.source_convention, "motionbuilder");
  EXPECT_EQ(map.target_convention, "cmu-asf");
  for (const auto& [from, to] : kAsfNames) EXPECT_EQ(map.source_of[asf->FindJoint(to)], mb.FindJoint(from)) << to;
}

TEST(Retarget, MeasuredJointsLeaveOutUnpairedJointsAndSecondsOnOneSourceBone) {
  // The walk without names for its thorax (Spine1) and with Neck and Neck1 on
  // one source bone: the ASF thorax follows nothing, upperneck follows the
  // Neck that lowerneck already takes; both are unmeasured, the rest measured.
  const ImportedClip walk = MakeSyntheticWalk({.frames = 2});
  const Skeleton& mb = *walk.clip.skeleton;
  const auto asf = OtherBody(mb);
  const RetargetMap map = FindRetargetMap(mb, *asf, {{"thorax", ""}, {"upperneck", "Neck"}});
  const std::vector<bool> measured = MeasuredJoints(map, *asf);
  ASSERT_EQ(measured.size(), asf->joints.size());
  for (int j = 0; j < asf->joint_count(); ++j) {
    const std::string& name = asf->joints[j].name;
    EXPECT_EQ(measured[j], name != "thorax" && name != "upperneck") << name;
  }
  EXPECT_TRUE(MeasuredJoints(FindRetargetMap(mb, *asf), *asf) == std::vector<bool>(asf->joints.size(), true));
}

// The largest angle, over frames and bones, between a target bone and the
// source bone its joints follow (zero-length source bones skipped), and the
// largest miss of the root from `root_scale` times the source root.
struct Following {
  double worst_angle = 0.0, worst_root = 0.0;
  int bones = 0;
};
// `turn` is applied to the source first (a retarget from a reference frame
// of the motion faces the target's rest facing at that frame); `ends`, when
// given, names the target joints whose bones (from their parents) count.
Following CompareBones(const Clip& source_clip, const Clip& out, const RetargetMap& map, double root_scale,
                       const glm::dquat& turn = glm::dquat(1.0, 0.0, 0.0, 0.0), const std::vector<std::string>& ends = {}) {
  const Skeleton& src = *source_clip.skeleton;
  const Skeleton& dst = *out.skeleton;
  FkJacobian source(src), target(dst);
  Following r;
  for (int f = 0; f < source_clip.frame_count; f += 5) {
    source.SetPose(source_clip.FrameValues(f));
    target.SetPose(out.FrameValues(f));
    r.worst_root = std::max(r.worst_root, glm::length(target.PointPosition(0) - root_scale * (turn * source.PointPosition(0))));
    for (int c = 1; c < dst.joint_count(); ++c) {
      const int j = dst.joints[c].parent;
      const glm::dvec3 bone_s = turn * (source.PointPosition(map.source_of[c]) - source.PointPosition(map.source_of[j]));
      const glm::dvec3 bone_d = target.PointPosition(c) - target.PointPosition(j);
      if (glm::length(bone_s) < 1e-3) continue;  // zero-length source bones (LHipJoint, LowerBack) carry no direction
      if (!ends.empty() && std::find(ends.begin(), ends.end(), dst.joints[c].name) == ends.end()) continue;
      r.worst_angle = std::max(r.worst_angle, std::acos(std::clamp(glm::dot(glm::normalize(bone_s), glm::normalize(bone_d)), -1.0, 1.0)));
      r.bones += f == 0;
    }
  }
  return r;
}

// Every bone of the target points, in model space, where the source's
// partner bone points, at every frame, although the rest poses, proportions,
// rotation orders and axis frames differ; the root moves 1.2 times as far.
TEST(Retarget, BonesFollowTheSourceBonesDirections) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 240});
  const auto asf = OtherBody(*walk.clip.skeleton);
  const RetargetMap map = FindRetargetMap(*walk.clip.skeleton, *asf);
  const Clip out = RetargetClip(walk.clip, asf, map);
  ASSERT_EQ(out.Validate(), "");
  ASSERT_EQ(out.frame_count, walk.clip.frame_count);
  const Following r = CompareBones(walk.clip, out, map, 1.2);
  EXPECT_GT(r.bones, 20);
  EXPECT_LT(r.worst_angle, 1e-4);  // 0.7 rad (the A-pose) without the rest-pose correction
  EXPECT_LT(r.worst_root, 1e-4);
}

// The walk re-expressed on a skeleton whose zero rotations are no pose, as
// ACCAD's MotionBuilder exports are: every joint from the Spine up has its
// frame turned a quarter turn about +Y (M' = M turn; the offsets below the
// Spine turned back, the channels re-solved), so every frame keeps its joint
// positions while at rest the upper body faces sideways: the arms' left is
// the legs' forward.
ImportedClip CrookedRestWalk(const ImportedClip& walk) {
  const glm::dquat turn = glm::angleAxis(glm::half_pi<double>(), glm::dvec3(0.0, 1.0, 0.0));
  auto s = std::make_shared<Skeleton>(*walk.clip.skeleton);
  const int spine = s->FindJoint("Spine");
  std::vector<bool> above(static_cast<std::size_t>(s->joint_count()), false);  // strictly below the Spine in the tree
  for (int j = spine + 1; j < s->joint_count(); ++j) {
    const int p = s->joints[j].parent;
    above[j] = p == spine || (p >= 0 && above[p]);
  }
  for (int j = 0; j < s->joint_count(); ++j)
    if (above[j]) s->joints[j].rest.translation = glm::vec3(glm::conjugate(turn) * glm::dvec3(s->joints[j].rest.translation));
  for (EndSite& e : s->end_sites)
    if (e.parent == spine || above[e.parent]) e.offset = glm::vec3(glm::conjugate(turn) * glm::dvec3(e.offset));
  EXPECT_EQ(s->Finalize(), "");
  ImportedClip out = walk;
  out.clip.skeleton = s;
  // The Spine: local' = local turn; a joint above it: local' = turn^-1 local turn.
  for (int j = spine; j < s->joint_count(); ++j) {
    if (j != spine && !above[j]) continue;
    const Joint& joint = s->joints[j];
    const JointChannelIndices& idx = s->joint_channels(j);
    glm::dvec3 previous(0.0);
    for (int f = 0; f < out.clip.frame_count; ++f) {
      glm::dvec3 angles(0.0);
      for (int a = 0; a < 3; ++a)
        if (const int c = idx[static_cast<int>(ChannelType::kEulerX) + a]; c >= 0) angles[a] = walk.clip.channel(c)[f];
      const glm::dquat pre(joint.pre_rotation), post(joint.post_rotation);
      const glm::dquat local = pre * EulerToQuat<double>(joint.rotation_order, angles) * post;
      const glm::dquat wanted = j == spine ? local * turn : glm::conjugate(turn) * local * turn;
      previous = QuatToEulerNear<double>(joint.rotation_order, glm::conjugate(pre) * wanted * glm::conjugate(post), previous);
      for (int a = 0; a < 3; ++a)
        if (const int c = idx[static_cast<int>(ChannelType::kEulerX) + a]; c >= 0) out.clip.channel(c)[f] = static_cast<float>(previous[a]);
    }
  }
  return out;
}

// Such a source is retargeted from a frame of its motion (the rest pose
// would give the facing from arms and legs that disagree): the bones follow
// the source's as from a skeleton with a standing rest pose.
TEST(Retarget, ASourceWhoseRestPoseDoesNotStandUsesAFrameOfItsMotion) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 240});
  const ImportedClip crooked = CrookedRestWalk(walk);
  FkJacobian a(*walk.clip.skeleton), b(*crooked.clip.skeleton);
  for (int f = 0; f < walk.clip.frame_count; f += 40) {  // the same motion
    a.SetPose(walk.clip.FrameValues(f));
    b.SetPose(crooked.clip.FrameValues(f));
    for (int j = 0; j < walk.clip.skeleton->joint_count(); ++j) ASSERT_LT(glm::length(a.PointPosition(j) - b.PointPosition(j)), 1e-5) << j;
  }
  EXPECT_EQ(ChooseReferenceFrame(walk.clip), -1);
  const int reference = ChooseReferenceFrame(crooked.clip);
  EXPECT_GE(reference, 0);
  const auto asf = OtherBody(*walk.clip.skeleton);
  const RetargetMap map = FindRetargetMap(*crooked.clip.skeleton, *asf);
  const Clip out = RetargetClip(crooked.clip, asf, map);
  // At the reference frame the output faces the target's rest facing: the
  // turn about +Y from the source's thighs' left there to the output's.
  FkJacobian s_fk(*crooked.clip.skeleton), t_fk(*asf);
  s_fk.SetPose(crooked.clip.FrameValues(reference));
  t_fk.SetPose(out.FrameValues(reference));
  auto left_angle = [](const FkJacobian& fk, int l, int r) {
    const glm::dvec3 v = fk.PointPosition(l) - fk.PointPosition(r);
    return std::atan2(v.z, v.x);
  };
  const Skeleton& cs = *crooked.clip.skeleton;
  const double yaw = left_angle(s_fk, cs.FindJoint("LeftUpLeg"), cs.FindJoint("RightUpLeg")) - left_angle(t_fk, asf->FindJoint("lfemur"), asf->FindJoint("rfemur"));
  // The legs follow exactly, and the root moves 1.2 times as far. (Bones
  // off a joint's first child, the clavicles off the thorax, keep the
  // target's rest twist about that child's bone: exact only when the
  // reference pose is the target's rest pose up to a swing of each bone.)
  const Following legs = CompareBones(crooked.clip, out, map, 1.2, glm::angleAxis(yaw, glm::dvec3(0.0, 1.0, 0.0)),
                                      {"ltibia", "lfoot", "ltoes", "rtibia", "rfoot", "rtoes"});
  EXPECT_EQ(legs.bones, 6);
  EXPECT_LT(legs.worst_angle, 1e-4);
  EXPECT_LT(legs.worst_root, 1e-4);
  // The crooked rest pose changes nothing: the same as the walk itself from that frame.
  const Clip plain = RetargetClip(walk.clip, asf, FindRetargetMap(*walk.clip.skeleton, *asf), {.reference_frame = reference});
  for (int c = 0; c < asf->channel_count(); ++c)
    for (int f = 0; f < out.frame_count; f += 7) ASSERT_NEAR(out.channel(c)[f], plain.channel(c)[f], 1e-3) << c << " " << f;
  // From the rest pose the facing comes from arms and legs a quarter turn apart: every bone turns away.
  const Clip from_rest = RetargetClip(crooked.clip, asf, map, {.reference_frame = RetargetOptions::kRestPose});
  EXPECT_GT(CompareBones(crooked.clip, from_rest, map, 1.2).worst_angle, 0.3);
}

// Names no convention knows: --map pairs every joint, and the hips, thighs
// and upper arms are found through the pairs; a pair naming a missing joint
// is refused.
TEST(Retarget, HandMadePairsServeUnknownNames) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 240});
  const Skeleton& mb = *walk.clip.skeleton;
  auto other = std::make_shared<Skeleton>(*OtherBody(mb));
  std::vector<std::pair<std::string, std::string>> pairs;
  for (int j = 0; j < other->joint_count(); ++j) {
    other->joints[j].name = "bone_" + std::to_string(j);
    pairs.emplace_back(other->joints[j].name, mb.joints[j].name);
  }
  ASSERT_EQ(other->Finalize(), "");
  EXPECT_THROW(FindRetargetMap(mb, *other), Error);  // no hips by name
  const RetargetMap map = FindRetargetMap(mb, *other, pairs);
  EXPECT_EQ(map.mapped, other->joint_count());
  const Following r = CompareBones(walk.clip, RetargetClip(walk.clip, other, map), map, 1.2);
  EXPECT_LT(r.worst_angle, 1e-4);
  EXPECT_LT(r.worst_root, 1e-4);
  // A pair that unmaps a joint: it keeps its rest rotation relative to its parent.
  pairs.emplace_back("bone_" + std::to_string(mb.FindJoint("Head")), "");
  EXPECT_EQ(FindRetargetMap(mb, *other, pairs).source_of[mb.FindJoint("Head")], -1);
  pairs.emplace_back("bone_99", "Hips");
  EXPECT_THROW(FindRetargetMap(mb, *other, pairs), Error);
}

// Played on its own skeleton, a clip comes back (joint positions and frames).
TEST(Retarget, OntoItsOwnSkeletonGivesTheClipBack) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 240});
  const Skeleton& s = *walk.clip.skeleton;
  const Clip out = RetargetClip(walk.clip, walk.clip.skeleton, FindRetargetMap(s, s));
  FkJacobian a(s), b(s);
  double worst = 0.0;
  for (int f = 0; f < walk.clip.frame_count; f += 3) {
    a.SetPose(walk.clip.FrameValues(f));
    b.SetPose(out.FrameValues(f));
    for (int j = 0; j < s.joint_count(); ++j) {
      const glm::dvec3 o(0.03, -0.02, 0.04);  // a point off the joint: its frame too
      worst = std::max(worst, glm::length(a.PointPosition(j, o) - b.PointPosition(j, o)));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

// A target joint with fewer DOFs (a 1-DOF knee) keeps what it can; its
// children are solved against the rotation it took, so the foot still points
// where the source's does.
TEST(Retarget, AJointWithFewerDofsDoesNotPullItsChildren) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 240});
  const Skeleton& mb = *walk.clip.skeleton;
  auto asf = std::make_shared<Skeleton>(*OtherBody(mb));
  const int knee = asf->FindJoint("ltibia");
  std::erase_if(asf->channels, [&](const Channel& c) { return c.joint == knee && c.type != ChannelType::kEulerX; });
  ASSERT_EQ(asf->Finalize(), "");
  const RetargetMap map = FindRetargetMap(mb, *asf);
  const Clip out = RetargetClip(walk.clip, asf, map);
  FkJacobian source(mb), target(*asf);
  const int foot = asf->FindJoint("lfoot"), toes = asf->FindJoint("ltoes");
  double worst = 0.0;
  for (int f = 0; f < walk.clip.frame_count; f += 5) {
    source.SetPose(walk.clip.FrameValues(f));
    target.SetPose(out.FrameValues(f));
    const glm::dvec3 bone_s = source.PointPosition(map.source_of[toes]) - source.PointPosition(map.source_of[foot]);
    const glm::dvec3 bone_d = target.PointPosition(toes) - target.PointPosition(foot);
    worst = std::max(worst, std::acos(std::clamp(glm::dot(glm::normalize(bone_s), glm::normalize(bone_d)), -1.0, 1.0)));
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(Retarget, RefusesSkeletonsWithoutAHumanoidBodyAndBadReferenceFrames) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 10});
  auto legless = std::make_shared<Skeleton>(*walk.clip.skeleton);
  for (Joint& j : legless->joints)
    if (j.name == "LeftUpLeg") j.name = "LeftStump";
  ASSERT_EQ(legless->Finalize(), "");
  try {
    FindRetargetMap(*walk.clip.skeleton, *legless);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left thigh"), std::string::npos) << e.what();
  }
  const RetargetMap map = FindRetargetMap(*walk.clip.skeleton, *walk.clip.skeleton);
  EXPECT_THROW(RetargetClip(walk.clip, walk.clip.skeleton, map, {.reference_frame = 10}), Error);
  RetargetMap short_map = map;
  short_map.source_of.pop_back();
  EXPECT_THROW(RetargetClip(walk.clip, walk.clip.skeleton, short_map), Error);
}

}  // namespace
}  // namespace wavanim

#include "wavanim/bake/synthetic_walk.h"

#include <cmath>
#include <numbers>

#include "wavanim/base/error.h"

namespace wavanim {

namespace {

struct JointSpec {
  const char* name;
  const char* parent;
  glm::vec3 offset;  // metres
};

// Bone vectors of a 1.75 m adult, Y up, facing +Z (the CMU BVH T-pose).
const JointSpec kJoints[] = {
    {"Hips", nullptr, {0, 0, 0}},
    {"LHipJoint", "Hips", {0, 0, 0}},
    {"LeftUpLeg", "LHipJoint", {0.09f, -0.09f, 0.02f}},
    {"LeftLeg", "LeftUpLeg", {0.0f, -0.42f, 0.0f}},
    {"LeftFoot", "LeftLeg", {0.0f, -0.41f, -0.01f}},
    {"LeftToeBase", "LeftFoot", {0.0f, -0.04f, 0.12f}},
    {"RHipJoint", "Hips", {0, 0, 0}},
    {"RightUpLeg", "RHipJoint", {-0.09f, -0.09f, 0.02f}},
    {"RightLeg", "RightUpLeg", {0.0f, -0.42f, 0.0f}},
    {"RightFoot", "RightLeg", {0.0f, -0.41f, -0.01f}},
    {"RightToeBase", "RightFoot", {0.0f, -0.04f, 0.12f}},
    {"LowerBack", "Hips", {0, 0, 0}},
    {"Spine", "LowerBack", {0.0f, 0.11f, -0.01f}},
    {"Spine1", "Spine", {0.0f, 0.11f, 0.0f}},
    {"Neck", "Spine1", {0.0f, 0.12f, 0.0f}},
    {"Neck1", "Neck", {0.0f, 0.07f, 0.01f}},
    {"Head", "Neck1", {0.0f, 0.07f, 0.0f}},
    {"LeftShoulder", "Spine1", {0.02f, 0.10f, 0.0f}},
    {"LeftArm", "LeftShoulder", {0.16f, 0.0f, 0.0f}},
    {"LeftForeArm", "LeftArm", {0.28f, 0.0f, 0.0f}},
    {"LeftHand", "LeftForeArm", {0.25f, 0.0f, 0.0f}},
    {"LeftFingerBase", "LeftHand", {0.05f, 0.0f, 0.0f}},
    {"LeftHandIndex1", "LeftFingerBase", {0.03f, 0.0f, 0.0f}},
    {"LThumb", "LeftHand", {0.02f, 0.0f, 0.03f}},
    {"RightShoulder", "Spine1", {-0.02f, 0.10f, 0.0f}},
    {"RightArm", "RightShoulder", {-0.16f, 0.0f, 0.0f}},
    {"RightForeArm", "RightArm", {-0.28f, 0.0f, 0.0f}},
    {"RightHand", "RightForeArm", {-0.25f, 0.0f, 0.0f}},
    {"RightFingerBase", "RightHand", {-0.05f, 0.0f, 0.0f}},
    {"RightHandIndex1", "RightFingerBase", {-0.03f, 0.0f, 0.0f}},
    {"RThumb", "RightHand", {-0.02f, 0.0f, 0.03f}},
};

struct EndSiteSpec {
  const char* parent;
  glm::vec3 offset;
};
const EndSiteSpec kEndSites[] = {
    {"LeftToeBase", {0.0f, 0.0f, 0.06f}},      {"RightToeBase", {0.0f, 0.0f, 0.06f}},
    {"Head", {0.0f, 0.11f, 0.0f}},             {"LeftHandIndex1", {0.03f, 0.0f, 0.0f}},
    {"LThumb", {0.02f, 0.0f, 0.02f}},          {"RightHandIndex1", {-0.03f, 0.0f, 0.0f}},
    {"RThumb", {-0.02f, 0.0f, 0.02f}},
};

}  // namespace

ImportedClip MakeSyntheticWalk(const SyntheticWalkOptions& options) {
  if (options.frames < 1 || !(options.sample_rate > 0)) throw Error("synthetic walk: frames and rate must be positive");
  auto skeleton = std::make_shared<Skeleton>();
  for (const JointSpec& spec : kJoints) {
    Joint joint;
    joint.name = spec.name;
    joint.parent = spec.parent ? skeleton->FindJoint(spec.parent) : -1;
    joint.rest.translation = spec.offset;
    joint.rotation_order = RotationOrder::ZYX;
    skeleton->joints.push_back(joint);
  }
  for (const EndSiteSpec& spec : kEndSites) skeleton->end_sites.push_back({skeleton->FindJoint(spec.parent), spec.offset});
  // Channels as in a CMU BVH: root "Xposition Yposition Zposition Zrotation
  // Yrotation Xrotation", every other joint "Zrotation Yrotation Xrotation".
  for (int j = 0; j < skeleton->joint_count(); ++j) {
    if (j == 0)
      for (const ChannelType t : {ChannelType::kTranslationX, ChannelType::kTranslationY, ChannelType::kTranslationZ})
        skeleton->channels.push_back({j, t});
    for (const ChannelType t : {ChannelType::kEulerZ, ChannelType::kEulerY, ChannelType::kEulerX})
      skeleton->channels.push_back({j, t});
  }
  if (const std::string problem = skeleton->Finalize(); !problem.empty()) throw Error("synthetic walk: " + problem);

  ImportedClip result;
  result.source.format = SourceFormat::kSynthetic;
  result.source.path = "synthetic-walk";
  result.source.unit_in_metres = 0.01;
  result.source.unit_name = "cm";
  result.source.unit_reason = "synthetic clip, exported in centimetres";
  Clip& clip = result.clip;
  clip.skeleton = skeleton;
  clip.sample_rate = options.sample_rate;
  clip.Allocate(options.frames);

  constexpr double kDeg = std::numbers::pi / 180.0;
  auto set = [&](const char* joint, ChannelType type, int frame, double value) {
    const int c = skeleton->joint_channels(skeleton->FindJoint(joint))[static_cast<int>(type)];
    clip.channel(c)[frame] = static_cast<float>(value);
  };
  using CT = ChannelType;
  for (int f = 0; f < options.frames; ++f) {
    const double t = f / options.sample_rate;
    const double phase = 2.0 * std::numbers::pi * options.stride_frequency * t;
    const double s = std::sin(phase), c = std::cos(phase);
    const double yaw = options.turn_degrees_per_second * t * kDeg;
    // Root: forward along the current heading (integrated analytically for a
    // steady turn), vertical bob at twice the stride frequency.
    const double w = options.turn_degrees_per_second * kDeg;
    const double x = std::abs(w) > 1e-9 ? options.speed * (1.0 - std::cos(yaw)) / w : 0.0;
    const double z = std::abs(w) > 1e-9 ? options.speed * std::sin(yaw) / w : options.speed * t;
    set("Hips", CT::kTranslationX, f, x + 0.02 * s);
    set("Hips", CT::kTranslationY, f, 0.93 + 0.025 * std::cos(2 * phase));
    set("Hips", CT::kTranslationZ, f, z);
    set("Hips", CT::kEulerY, f, yaw + 6 * kDeg * s);
    set("Hips", CT::kEulerZ, f, 3 * kDeg * c);
    set("Hips", CT::kEulerX, f, 4 * kDeg + 2 * kDeg * std::sin(2 * phase));
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      const double ls = sign * s, lc = sign * c;
      const char* up = side == 0 ? "LeftUpLeg" : "RightUpLeg";
      const char* knee = side == 0 ? "LeftLeg" : "RightLeg";
      const char* foot = side == 0 ? "LeftFoot" : "RightFoot";
      const char* toe = side == 0 ? "LeftToeBase" : "RightToeBase";
      const char* arm = side == 0 ? "LeftArm" : "RightArm";
      const char* fore = side == 0 ? "LeftForeArm" : "RightForeArm";
      const char* hand = side == 0 ? "LeftHand" : "RightHand";
      set(up, CT::kEulerX, f, -28 * kDeg * ls);
      set(up, CT::kEulerZ, f, sign * (2 * kDeg + 2 * kDeg * lc));
      set(up, CT::kEulerY, f, sign * 3 * kDeg * ls);
      // Knee flexes (positive X) most in swing, nearly straight at heel strike.
      const double swing = 0.5 * (1.0 + std::sin(phase * 1.0 + sign * std::numbers::pi / 2 + 0.6));
      set(knee, CT::kEulerX, f, (5 + 55 * swing * swing) * kDeg);
      set(foot, CT::kEulerX, f, (-5 + 15 * std::sin(phase + sign * 1.2)) * kDeg);
      set(foot, CT::kEulerZ, f, sign * 2 * kDeg);
      set(toe, CT::kEulerX, f, 10 * kDeg * std::max(0.0, -lc));
      // Arms hang down from the T-pose and swing against the legs.
      set(arm, CT::kEulerZ, f, -sign * 72 * kDeg + sign * 3 * kDeg * lc);
      set(arm, CT::kEulerY, f, 20 * kDeg * ls);
      set(fore, CT::kEulerY, f, sign * (18 + 12 * (1 + ls)) * kDeg);
      set(hand, CT::kEulerX, f, 8 * kDeg * ls);
    }
    set("Spine", CT::kEulerY, f, -4 * kDeg * s);
    set("Spine1", CT::kEulerY, f, -3 * kDeg * s);
    set("Spine1", CT::kEulerX, f, 2 * kDeg);
    set("Neck", CT::kEulerY, f, 3 * kDeg * s);
    set("Head", CT::kEulerX, f, -4 * kDeg + 1.5 * kDeg * std::cos(2 * phase));
  }
  return result;
}

}  // namespace wavanim

// The skeleton: joints in depth-first order (every parent before its children),
// their rest (bind) local transforms, and the layout of the animated channels.
//
// A joint's local transform at a given sample (see local_pose.h):
//   translation = rest_translation, each component replaced by its channel if animated
//                 (BVH position channels carry the whole local translation)
//   rotation    = if quaternion channels: the (normalised) quaternion
//                 elif Euler channels:   pre_rotation * EulerToQuat(rotation_order, angles) * post_rotation
//                 else:                  rest_rotation
//   scale       = rest_scale, each component replaced by its channel if animated
// pre/post rotations express the ASF `axis` frame (local = C * M * C^-1); they
// are identity for BVH.
//
// Units: metres and radians.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wavanim/runtime/rotation.h"
#include "wavanim/runtime/transform.h"

namespace wavanim {

enum class ChannelType : std::uint8_t {
  kTranslationX, kTranslationY, kTranslationZ,
  kEulerX, kEulerY, kEulerZ,
  kQuaternionX, kQuaternionY, kQuaternionZ, kQuaternionW,
  kScaleX, kScaleY, kScaleZ,
};
inline constexpr int kChannelTypeCount = 13;

std::string_view ChannelTypeName(ChannelType type);  // "tx", "rx", "qw", "sz", ...
inline bool IsTranslation(ChannelType t) { return t <= ChannelType::kTranslationZ; }
inline bool IsEuler(ChannelType t) { return t >= ChannelType::kEulerX && t <= ChannelType::kEulerZ; }
inline bool IsQuaternion(ChannelType t) { return t >= ChannelType::kQuaternionX && t <= ChannelType::kQuaternionW; }
inline bool IsScale(ChannelType t) { return t >= ChannelType::kScaleX; }
// The axis (0..2) of a translation/Euler/scale channel, or the component (0..3 = x,y,z,w) of a quaternion channel.
int ChannelComponent(ChannelType t);

struct Channel {
  std::int32_t joint = 0;
  ChannelType type = ChannelType::kTranslationX;
  // Optional per-DOF limits (radians for Euler channels, metres for translation),
  // e.g. from ASF `limits`. Used by the poser, never to clamp playback.
  bool has_limits = false;
  float lower = 0.0f;
  float upper = 0.0f;
};

struct Joint {
  std::string name;
  std::int32_t parent = -1;  // -1 for a root; otherwise < this joint's index
  Transform rest;            // rest (bind) local transform
  RotationOrder rotation_order = RotationOrder::ZYX;
  glm::quat pre_rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat post_rotation{1.0f, 0.0f, 0.0f, 0.0f};
};

// A leaf point that is not a joint (BVH "End Site", the end of an ASF leaf bone):
// it has no channels but defines bone lengths and is exported back.
struct EndSite {
  std::int32_t parent = 0;
  glm::vec3 offset{0.0f};
};

// Index of each channel of a joint, or -1: indexed by ChannelType.
using JointChannelIndices = std::array<std::int32_t, kChannelTypeCount>;

class Skeleton {
 public:
  std::vector<Joint> joints;
  std::vector<EndSite> end_sites;
  // Animated channels in source order (the order of a BVH frame line / AMC bone line).
  std::vector<Channel> channels;

  int joint_count() const { return static_cast<int>(joints.size()); }
  int channel_count() const { return static_cast<int>(channels.size()); }

  // Checks the invariants above (parent order, unique names, channel joints in
  // range, no duplicate channel, quaternion channels complete, no Euler and
  // quaternion channels on one joint, finite rest values) and builds the
  // per-joint channel index table. Returns an empty string when valid,
  // otherwise a description of the first problem. Call after editing.
  std::string Finalize();

  // Valid after Finalize().
  const JointChannelIndices& joint_channels(int joint) const { return joint_channels_[joint]; }
  int FindJoint(std::string_view name) const;  // -1 if absent
  bool HasEulerRotation(int joint) const;
  bool HasQuaternionRotation(int joint) const;

  // Sum over children and end sites of the distance to them: l_j of the
  // positional distortion (docs/metrics.md).
  std::vector<double> BoneLengths() const;

  // 64-bit FNV-1a hash of names, parents, channel layout and rotation orders
  // (not of bone lengths): two skeletons with the same hash animate alike.
  std::uint64_t LayoutHash() const;

 private:
  std::vector<JointChannelIndices> joint_channels_;
};

}  // namespace wavanim

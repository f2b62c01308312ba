#include "wavanim/runtime/skeleton.h"

#include <cmath>
#include <unordered_set>

#include "wavanim/runtime/fnv1a.h"

namespace wavanim {

namespace {
constexpr std::string_view kChannelNames[kChannelTypeCount] = {"tx", "ty", "tz", "rx", "ry", "rz", "qx",
                                                               "qy", "qz", "qw", "sx", "sy", "sz"};
bool Finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool Finite(const glm::quat& q) { return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w); }
}  // namespace

std::string_view ChannelTypeName(ChannelType type) { return kChannelNames[static_cast<int>(type)]; }

int ChannelComponent(ChannelType t) {
  const int v = static_cast<int>(t);
  if (IsTranslation(t)) return v;
  if (IsEuler(t)) return v - static_cast<int>(ChannelType::kEulerX);
  if (IsQuaternion(t)) return v - static_cast<int>(ChannelType::kQuaternionX);
  return v - static_cast<int>(ChannelType::kScaleX);
}

std::string Skeleton::Finalize() {
  joint_channels_.assign(joints.size(), JointChannelIndices{});
  for (auto& row : joint_channels_) row.fill(-1);
  std::unordered_set<std::string_view> names;
  for (int j = 0; j < joint_count(); ++j) {
    const Joint& joint = joints[j];
    if (joint.name.empty()) return "joint " + std::to_string(j) + " has no name";
    if (!names.insert(joint.name).second) return "duplicate joint name '" + joint.name + "'";
    if (joint.parent < -1 || joint.parent >= j)
      return "joint '" + joint.name + "' has parent index " + std::to_string(joint.parent) +
             " (parents must come before their children)";
    if (!Finite(joint.rest.translation) || !Finite(joint.rest.rotation) || !Finite(joint.rest.scale) ||
        !Finite(joint.pre_rotation) || !Finite(joint.post_rotation))
      return "joint '" + joint.name + "' has a non-finite rest transform";
  }
  for (const EndSite& site : end_sites) {
    if (site.parent < 0 || site.parent >= joint_count()) return "end site with invalid parent";
    if (!Finite(site.offset)) return "end site with a non-finite offset";
  }
  for (int c = 0; c < channel_count(); ++c) {
    const Channel& ch = channels[c];
    if (ch.joint < 0 || ch.joint >= joint_count()) return "channel " + std::to_string(c) + " has an invalid joint";
    if (static_cast<int>(ch.type) >= kChannelTypeCount) return "channel " + std::to_string(c) + " has an invalid type";
    auto& slot = joint_channels_[ch.joint][static_cast<int>(ch.type)];
    if (slot >= 0)
      return "joint '" + joints[ch.joint].name + "' has two " + std::string(ChannelTypeName(ch.type)) + " channels";
    slot = c;
    if (ch.has_limits && !(std::isfinite(ch.lower) && std::isfinite(ch.upper) && ch.lower <= ch.upper))
      return "channel " + std::to_string(c) + " has invalid limits";
  }
  for (int j = 0; j < joint_count(); ++j) {
    const auto& idx = joint_channels_[j];
    int quats = 0;
    for (int k = 0; k < 4; ++k) quats += idx[static_cast<int>(ChannelType::kQuaternionX) + k] >= 0;
    if (quats != 0 && quats != 4) return "joint '" + joints[j].name + "' has an incomplete quaternion";
    if (quats == 4 && HasEulerRotation(j)) return "joint '" + joints[j].name + "' has both Euler and quaternion channels";
  }
  return {};
}

int Skeleton::FindJoint(std::string_view name) const {
  for (int j = 0; j < joint_count(); ++j)
    if (joints[j].name == name) return j;
  return -1;
}

bool Skeleton::HasEulerRotation(int joint) const {
  const auto& idx = joint_channels_[joint];
  return idx[static_cast<int>(ChannelType::kEulerX)] >= 0 || idx[static_cast<int>(ChannelType::kEulerY)] >= 0 ||
         idx[static_cast<int>(ChannelType::kEulerZ)] >= 0;
}

bool Skeleton::HasQuaternionRotation(int joint) const {
  return joint_channels_[joint][static_cast<int>(ChannelType::kQuaternionW)] >= 0;
}

std::vector<double> Skeleton::BoneLengths() const {
  std::vector<double> lengths(joints.size(), 0.0);
  for (int j = 0; j < joint_count(); ++j) {
    const int p = joints[j].parent;
    if (p >= 0) lengths[p] += glm::length(glm::dvec3(joints[j].rest.translation));
  }
  for (const EndSite& site : end_sites) lengths[site.parent] += glm::length(glm::dvec3(site.offset));
  return lengths;
}

std::uint64_t Skeleton::LayoutHash() const {
  std::uint64_t h = kFnv1aOffset;
  auto mix = [&h](const void* data, std::size_t size) { h = Fnv1a64(data, size, h); };
  for (const Joint& joint : joints) {
    mix(joint.name.data(), joint.name.size() + 1);
    const std::int32_t parent = joint.parent;
    const auto order = static_cast<std::uint8_t>(joint.rotation_order);
    mix(&parent, sizeof parent);
    mix(&order, sizeof order);
  }
  for (const Channel& ch : channels) {
    const std::int32_t joint = ch.joint;
    const auto type = static_cast<std::uint8_t>(ch.type);
    mix(&joint, sizeof joint);
    mix(&type, sizeof type);
  }
  return h;
}

}  // namespace wavanim

#include "wavanim/runtime/clip_base_pose.h"

#include <algorithm>

#include "wavanim/runtime/signal_pose.h"

namespace wavanim {

std::string ClipBasePose::Build(const WaveletClip& clip, const Skeleton& skeleton) {
  *this = ClipBasePose();
  if (clip.empty()) return "the clip is empty";
  if (std::string problem = clip.CheckSkeleton(skeleton); !problem.empty()) return problem;
  // Every joint converted with the animated signals at 0; the static joints' are kept.
  const std::vector<float> zeros(clip.animated_count(), 0.0f);
  std::vector<Transform> transforms(static_cast<std::size_t>(clip.joint_count()));
  SignalsToLocalPose(clip, skeleton, nullptr, zeros.data(), nullptr, 0.0f, {}, transforms);
  // The animated joints' slots with the constants in place (the animated
  // slots are overwritten per sample), and which animated signal fills which slot.
  const auto joints = clip.joints();
  const auto signals = clip.signals();
  slot_begin_.push_back(0);
  bool unit_scale = true;  // every animated joint's scale slots 1 or animated: six slots stored
  for (int j = 0; j < clip.joint_count(); ++j) {
    const std::size_t first = signal_slots_.size();
    bool animated_slot[9] = {};
    for (int i = joints[j].first_signal; i < joints[j].first_signal + joints[j].signal_count; ++i)
      if (signals[i].flags & wclip::kAnimated) {
        const int slot = SlotOfSignalKind(signals[i].kind);
        signal_slots_.push_back({clip.value_positions()[signals[i].index], static_cast<std::uint8_t>(slot)});
        animated_slot[slot] = true;
      }
    if (signal_slots_.size() == first) {
      static_joints_.push_back(static_cast<std::uint16_t>(j));
      static_transforms_.push_back(transforms[j]);
      continue;
    }
    animated_joints_.push_back(static_cast<std::uint16_t>(j));
    animated_rotation_sources_.push_back(joints[j].rotation_source);
    slot_begin_.push_back(static_cast<std::uint32_t>(signal_slots_.size()));
    slots_.resize(slots_.size() + 9);
    float* slot = slots_.data() + slots_.size() - 9;
    GatherJointSlots(clip, skeleton, j, zeros.data(), zeros.data(), 0.0f, slot);
    for (int k = 6; k < 9; ++k) unit_scale = unit_scale && (animated_slot[k] || slot[k] == 1.0f);
  }
  if (unit_scale) {  // the scale slots are set to 1 per sample instead
    for (std::size_t k = 0; k < animated_joints_.size(); ++k) std::copy(slots_.begin() + 9 * k, slots_.begin() + 9 * k + 6, slots_.begin() + 6 * k);
    slots_.resize(6 * animated_joints_.size());
    slots_per_joint_ = 6;
  }
  content_id_ = clip.content_id();
  return {};
}

}  // namespace wavanim

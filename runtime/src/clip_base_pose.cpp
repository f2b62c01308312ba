#include "wavanim/runtime/clip_base_pose.h"

#include "wavanim/runtime/signal_pose.h"

namespace wavanim {

std::string ClipBasePose::Build(const WaveletClip& clip, const Skeleton& skeleton) {
  *this = ClipBasePose();
  if (clip.empty()) return "the clip is empty";
  if (std::string problem = clip.CheckSkeleton(skeleton); !problem.empty()) return problem;
  // Every joint converted with the animated signals at 0: the entries of the
  // joints with animated signals are converted again per sample anyway.
  const std::vector<float> zeros(clip.animated().size(), 0.0f);
  transforms_.resize(static_cast<std::size_t>(clip.joint_count()));
  SignalsToLocalPose(clip, skeleton, nullptr, zeros.data(), nullptr, 0.0f, {}, transforms_);
  // The animated joints' slots with the constants in place (the animated
  // slots are overwritten per sample), and which animated signal fills which slot.
  const auto joints = clip.joints();
  const auto signals = clip.signals();
  slot_begin_.push_back(0);
  for (int j = 0; j < clip.joint_count(); ++j) {
    const std::size_t first = signal_slots_.size();
    for (int i = joints[j].first_signal; i < joints[j].first_signal + joints[j].signal_count; ++i)
      if (signals[i].flags & wclip::kAnimated)
        signal_slots_.push_back({clip.value_positions()[signals[i].index], static_cast<std::uint8_t>(SlotOfSignalKind(signals[i].kind))});
    if (signal_slots_.size() == first) continue;
    animated_joints_.push_back(static_cast<std::uint16_t>(j));
    slot_begin_.push_back(static_cast<std::uint32_t>(signal_slots_.size()));
    slots_.resize(slots_.size() + 9);
    GatherJointSlots(clip, skeleton, j, zeros.data(), zeros.data(), 0.0f, slots_.data() + slots_.size() - 9);
  }
  content_id_ = clip.content_id();
  return {};
}

}  // namespace wavanim

// The time-independent part of a clip's pose on one skeleton
// (docs/runtime.md#base-pose): every joint's rest transform with the clip's
// constant signals applied and, for joints whose rotation signals are all
// constant, the rotation they give. A sampler given one copies it and then
// converts only the joints with animated signals, so a frame costs what the
// clip animates rather than joints x 9 signals (an ACL clip: 54 animated of
// 252 signals).
//
// Built once when a clip is bound to a skeleton (it allocates), immutable,
// shared by every character that plays the clip on that skeleton: it depends
// on the skeleton's rest transforms, which the clip's layout hash does not
// cover, so build one per (clip, skeleton) pair.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

class ClipBasePose {
 public:
  // Empty string on success; else why not (the clip's CheckSkeleton message),
  // and *this is left empty.
  std::string Build(const WaveletClip& clip, const Skeleton& skeleton);

  // Built for this clip (by content id and joint count).
  bool Fits(const WaveletClip& clip) const {
    return !clip.empty() && content_id_ == clip.content_id() && transforms_.size() == static_cast<std::size_t>(clip.joint_count());
  }
  std::span<const Transform> transforms() const { return transforms_; }
  // The joints with at least one animated signal, in increasing order.
  std::span<const std::uint16_t> animated_joints() const { return animated_joints_; }

  // For animated joint k (animated_joints()[k]): its nine conversion slots
  // (translation, rotation signals, scale: signal_pose.h) with the rest values
  // and the constant signals in place, slots()[9k .. 9k + 9), and the animated
  // signals that fill the others, signal_slots()[slot_begin()[k] ..
  // slot_begin()[k + 1]). A sample copies the nine and gathers only these:
  // an ACL joint has nine signals, most of them constant.
  struct SignalSlot {
    std::uint16_t value;   // the animated signal's value position (WaveletClip::value_positions)
    std::uint8_t slot;     // 0..8
  };
  std::span<const float> slots() const { return slots_; }
  std::span<const SignalSlot> signal_slots() const { return signal_slots_; }
  std::span<const std::uint32_t> slot_begin() const { return slot_begin_; }

 private:
  std::uint64_t content_id_ = 0;
  std::vector<Transform> transforms_;
  std::vector<std::uint16_t> animated_joints_;
  std::vector<float> slots_;
  std::vector<SignalSlot> signal_slots_;
  std::vector<std::uint32_t> slot_begin_;
};

}  // namespace wavanim

// The time-independent part of a clip's pose on one skeleton
// (docs/runtime.md#base-pose): the transforms of the joints without animated
// signals (rest transform, constant signals applied), and for the others the
// conversion slots with the constants in place. A sampler given one copies
// the static joints and converts only the joints with animated signals, so a frame costs what the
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
    return !clip.empty() && content_id_ == clip.content_id() &&
           static_joints_.size() + animated_joints_.size() == static_cast<std::size_t>(clip.joint_count());
  }
  // The joints without animated signals, in increasing order, and their
  // transforms (static_transforms()[k] is joint static_joints()[k]'s). Only
  // these: a cold sample reads every byte of the base pose, and the animated
  // joints' transforms would be overwritten (44-bone ACL clips: 14 static
  // joints, 560 bytes instead of 1 760).
  std::span<const std::uint16_t> static_joints() const { return static_joints_; }
  std::span<const Transform> static_transforms() const { return static_transforms_; }
  // The joints with at least one animated signal, in increasing order, and
  // their rotation sources (the clip's joint table, which a sample then need
  // not read).
  std::span<const std::uint16_t> animated_joints() const { return animated_joints_; }
  std::span<const std::uint8_t> animated_rotation_sources() const { return animated_rotation_sources_; }

  // For animated joint k (animated_joints()[k]): its conversion slots
  // (translation, rotation signals, scale: signal_pose.h) with the rest values
  // and the constant signals in place, slots()[S k .. S k + S) with S =
  // slots_per_joint(), and the animated signals that fill the others,
  // signal_slots()[slot_begin()[k] .. slot_begin()[k + 1]). A sample copies
  // the S and gathers only these: an ACL joint has nine signals, most of them
  // constant. S is 6 when every animated joint's scale slots are 1 or
  // animated (the scale then starts at 1): a third fewer bytes to read cold.
  struct SignalSlot {
    std::uint16_t value;   // the animated signal's value position (WaveletClip::value_positions)
    std::uint8_t slot;     // 0..8
  };
  std::span<const float> slots() const { return slots_; }
  int slots_per_joint() const { return slots_per_joint_; }
  std::span<const SignalSlot> signal_slots() const { return signal_slots_; }
  std::span<const std::uint32_t> slot_begin() const { return slot_begin_; }

  // The bytes a sample reads from it (the arrays above): what it adds to the
  // memory a clip costs, once per clip and skeleton.
  std::size_t size_bytes() const {
    return static_joints().size_bytes() + static_transforms().size_bytes() + animated_joints().size_bytes() + animated_rotation_sources().size_bytes() +
           slots().size_bytes() + signal_slots().size_bytes() + slot_begin().size_bytes();
  }

 private:
  std::uint64_t content_id_ = 0;
  std::vector<std::uint16_t> static_joints_;
  std::vector<Transform> static_transforms_;
  std::vector<std::uint16_t> animated_joints_;
  std::vector<std::uint8_t> animated_rotation_sources_;
  std::vector<float> slots_;
  int slots_per_joint_ = 9;
  std::vector<SignalSlot> signal_slots_;
  std::vector<std::uint32_t> slot_begin_;
};

}  // namespace wavanim

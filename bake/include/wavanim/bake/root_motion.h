// Root-motion extraction (docs/runtime.md#root-motion): splits the root
// joint's motion into a root-motion track and an in-place clip, so that a game
// moves the character by the track's deltas (runtime/root_motion.h) and
// plays the in-place pose on it.
#pragma once

#include <memory>
#include <string>

#include "wavanim/runtime/clip.h"

namespace wavanim {

enum class RootMotionMode {
  kPlanar,  // the ground-plane translation and the heading (twist about up): Unreal's and Unity's default
  kFull,    // the root's whole translation and rotation: the in-place root stays at the origin
};
// "planar" or "full"; nullopt-like empty mode name → throws UsageError.
RootMotionMode ParseRootMotionMode(const std::string& name);

struct RootMotionSplit {
  // The source with the root's local transform replaced by track^-1 * root
  // (the other joints' channels unchanged, bit for bit).
  Clip in_place;
  // A one-joint clip ("root_motion") of the same frames and rate: planar, two
  // ground translations and the heading angle about `up` (unwrapped); full,
  // three translations and a quaternion. Its skeleton is its own.
  Clip track;
  int up_axis = 1;
};

// Throws wavanim::Error when the root has no translation channel on a ground
// axis (nothing moves it, nothing to extract).
RootMotionSplit SplitRootMotion(const Clip& clip, RootMotionMode mode);

}  // namespace wavanim

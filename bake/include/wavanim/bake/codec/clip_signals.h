// A clip as the codec's signals (docs/compression.md#signals): one smooth
// real-valued signal per degree of freedom, grouped by joint.
//
//  - translation and scale channels: as they are (metres);
//  - Euler channels: unwrapped (each sample moved by a multiple of 2 pi to the
//    nearest of the previous one), so a ±180° wrap costs nothing;
//  - quaternion channels: the rotation vector log(q) (axis * angle), with the
//    sign of q chosen continuous over time so the vector never jumps.
// Channels and signals map one to one except for quaternions (4 -> 3).
//
// A joint with all three Euler channels may be given as a rotation vector
// instead (`as_rotation_vector[j]` != 0): the three signals are then
// log(pre · EulerToQuat(angles) · post), sign-continuous like a quaternion
// track's, and are written back as the Euler angles nearest the previous
// frame's. The baker chooses per joint by bytes (compression.md#signals).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wavanim/runtime/clip.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

struct ClipSignal {
  int joint = 0;
  wclip::SignalKind kind = wclip::SignalKind::kTranslationX;
  std::vector<double> values;  // one per frame
};

struct ClipSignals {
  int frame_count = 0;
  // Sorted by joint, then by kind.
  std::vector<ClipSignal> signals;
  // Per joint: how its rotation is formed.
  std::vector<wclip::RotationSource> rotation_source;
};

// True when joint j has all three Euler channels (it can be coded as a rotation vector).
bool HasFullEulerRotation(const Skeleton& skeleton, int j);

// The signals a skeleton's channels give (values left empty); joints flagged
// in `as_rotation_vector` (per joint; empty = none) that have all three Euler
// channels get rotation-vector signals.
ClipSignals SignalLayout(const Skeleton& skeleton, std::span<const std::uint8_t> as_rotation_vector = {});
// SignalLayout() with every signal's values taken from the clip.
ClipSignals ExtractSignals(const Clip& clip, std::span<const std::uint8_t> as_rotation_vector = {});

// The value a signal takes when it is left out of an asset: the rest
// translation / scale component, 0 for an Euler angle, the rest rotation's
// rotation vector component.
double DefaultSignalValue(const Skeleton& skeleton, int joint, wclip::SignalKind kind);

// Writes signals back as the clip's channels: Euler angles wrapped into
// [-pi, pi] (the source's range), rotation vectors as unit quaternions.
// `signals` holds every signal of SignalLayout(*clip->skeleton), with values.
// With `previous_signals` (of the same skeleton and frame count) and the
// clip they gave, a rotation-vector joint whose three signals equal those is
// copied from previous_clip instead of converted again (same result).
void SignalsToClip(const ClipSignals& signals, Clip* clip, const ClipSignals* previous_signals = nullptr, const Clip* previous_clip = nullptr);

}  // namespace wavanim

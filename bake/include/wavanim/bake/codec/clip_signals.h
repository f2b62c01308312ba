// A clip as the codec's signals (docs/compression.md#signals): one smooth
// real-valued signal per degree of freedom, grouped by joint.
//
//  - translation and scale channels: as they are (metres);
//  - Euler channels: unwrapped (each sample moved by a multiple of 2 pi to the
//    nearest of the previous one), so a ±180° wrap costs nothing;
//  - quaternion channels: the rotation vector log(q) (axis * angle), with the
//    sign of q chosen continuous over time so the vector never jumps.
// Channels and signals map one to one except for quaternions (4 -> 3).
#pragma once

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

// The signals a skeleton's channels give (values left empty).
ClipSignals SignalLayout(const Skeleton& skeleton);
// SignalLayout() with every signal's values taken from the clip.
ClipSignals ExtractSignals(const Clip& clip);

// The value a signal takes when it is left out of an asset: the rest
// translation / scale component, 0 for an Euler angle, the rest rotation's
// rotation vector component.
double DefaultSignalValue(const Skeleton& skeleton, int joint, wclip::SignalKind kind);

// Writes signals back as the clip's channels: Euler angles wrapped into
// [-pi, pi] (the source's range), rotation vectors as unit quaternions.
// `signals` holds every signal of SignalLayout(*clip->skeleton), with values.
void SignalsToClip(const ClipSignals& signals, Clip* clip);

}  // namespace wavanim

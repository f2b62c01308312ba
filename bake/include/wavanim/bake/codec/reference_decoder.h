// The codec's reference decoder: a whole .wclip back to an uncompressed clip,
// by dequantising every coefficient and running the full inverse transform
// per signal (wavelet::Inverse). It shares only the format parsing with the
// runtime's point-evaluating sampler, so each checks the other (tests).
#pragma once

#include <memory>
#include <vector>

#include "wavanim/bake/codec/clip_signals.h"
#include "wavanim/runtime/clip.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

// Every signal of SignalLayout(*skeleton) at every frame: animated ones
// decoded, constant ones repeated, absent ones at their default. Animated
// signal values are returned unwrapped (as stored).
ClipSignals DecodeSignals(const WaveletClip& clip, const Skeleton& skeleton);

// The last decode, for a caller that decodes many similar clips (the bake's
// search): a joint whose signals are unchanged is copied from it instead of
// converted again (rotation vectors back to Euler angles are the costly
// part). The result is the same as without it.
struct DecodeCache {
  ClipSignals signals;
  Clip clip;
};

// The decoded clip (the skeleton must be the one the clip was baked for;
// throws wavanim::Error otherwise). Foot corrections are not applied here
// (see foot_correction.h).
Clip DecodeWaveletClip(const WaveletClip& clip, std::shared_ptr<const Skeleton> skeleton, DecodeCache* cache = nullptr);

// All coefficients of animated signal a, dequantised.
std::vector<double> DequantisedCoefficients(const WaveletClip& clip, int a);

}  // namespace wavanim

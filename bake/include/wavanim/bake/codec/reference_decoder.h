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
// With level_of_detail > 0, the coefficients SamplingJob::level_of_detail
// drops read as 0: a packed clip's finest detail segments, a resident clip's
// residuals (its keys and the predictions between them remain).
ClipSignals DecodeSignals(const WaveletClip& clip, const Skeleton& skeleton, int level_of_detail = 0);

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
Clip DecodeWaveletClip(const WaveletClip& clip, std::shared_ptr<const Skeleton> skeleton, DecodeCache* cache = nullptr, int level_of_detail = 0);

// All coefficients of animated signal a, dequantised (at a level of detail, as DecodeSignals).
std::vector<double> DequantisedCoefficients(const WaveletClip& clip, int a, int level_of_detail = 0);

// The bytes a sample at `level_of_detail` reads from the clip's buffer: all
// of it at 0; without the dropped detail planes (packed) or the residual
// blocks (resident) above.
std::size_t LevelOfDetailBytes(const WaveletClip& clip, int level_of_detail);

}  // namespace wavanim

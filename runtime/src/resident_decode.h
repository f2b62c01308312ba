// The sampler's decode of a resident clip (resident_payload.h): internal to
// the runtime, used by SamplingJob.
#pragma once

#include <cstdint>

#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim::detail {

// Writes the value of every selected animated signal (selected[a] != 0) at
// stored frame `frame` into v0[a] and, when v1 is not null, at frame + 1 into
// v1[a] (frame + 1 < frame count then). keys_only: the residuals are taken as
// 0, the coarse level of detail; the residual blocks are then not read.
void DecodeResidentFrames(const WaveletClip& clip, int frame, const std::uint8_t* selected, bool keys_only, float* v0, float* v1);

// Prefetches what DecodeResidentFrames(clip, frame, ...) reads.
void PrefetchResidentFrames(const WaveletClip& clip, int frame, bool keys_only);

}  // namespace wavanim::detail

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
// `scratch` holds 2 x the animated signal count.
void DecodeResidentFrames(const WaveletClip& clip, int frame, const std::uint8_t* selected, bool keys_only, std::int32_t* scratch, float* v0,
                          float* v1);

// A decoded block, the cursor a character playing the clip keeps
// (SamplingContext): per signal its first key (with the key minimum) and the
// difference to the next, and every interior frame's residual, frame-major
// (residual[(j - 1) * signals + a]). Reading a frame from it is a few
// integer operations per signal, independent between signals.
struct ResidentBlockView {
  std::int32_t* base;
  std::int32_t* delta;
  std::int32_t* residual;
};

// Decodes block `block` of every signal into `out` (residuals 0 when keys_only).
void DecodeResidentBlock(const WaveletClip& clip, int block, bool keys_only, const ResidentBlockView& out);

// DecodeResidentFrames from a block decoded by DecodeResidentBlock (the one holding `frame`).
void ResidentFramesFromBlock(const WaveletClip& clip, int block, int frame, const std::uint8_t* selected, const ResidentBlockView& in, float* v0, float* v1);

// The block holding stored frame `frame` (the last frame: the last block).
int ResidentBlockOf(const WaveletClip& clip, int frame);

// Prefetches what DecodeResidentFrames(clip, frame, ...) reads.
void PrefetchResidentFrames(const WaveletClip& clip, int frame, bool keys_only);

}  // namespace wavanim::detail

// Helpers for the codec and runtime tests: synthetic clips with every kind of
// rotation channel, and loading baked bytes.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim::testing {

// The synthetic walk of `frames` frames, default options.
inline ImportedClip Walk(int frames) {
  SyntheticWalkOptions options;
  options.frames = frames;
  return MakeSyntheticWalk(options);
}

// A packed clip with the tables of the packed clip `wc`, the animated entries
// `animated` (steps, biases and widths that hold the new coefficients) and
// animated signal a's coefficients q[a].
std::string PackedClipWith(const WaveletClip& wc, std::span<const wclip::AnimatedEntry> animated, const std::vector<std::vector<std::int32_t>>& q);

// The synthetic walk with every Euler joint turned into quaternion channels
// (as glTF and ACL clips store them), same motion.
ImportedClip QuaternionWalk(int frames);

inline WaveletClipFile LoadBaked(const std::string& bytes) {
  WaveletClipFile file;
  const std::string error = file.Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, "baked");
  if (!error.empty()) ADD_FAILURE() << error;
  return file;
}

}  // namespace wavanim::testing

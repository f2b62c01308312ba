// Many characters playing one .wclip, each at its own phase (golden-ratio
// offsets, looping) with its own SamplingContext: sampled, then put in model
// space. The viewer's crowd (web/wasm) and `wavanim sample --crowd` run this
// same code, so the WebAssembly and native costs per character compare.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wavanim/bake/wclip_sampler.h"

namespace wavanim {

class CrowdSampler {
 public:
  struct Cost {
    double sample_ms = 0, model_ms = 0;  // this frame's, all characters
  };
  // One frame at `time` for `count` characters of `clip` (the characters'
  // contexts are kept from frame to frame). Throws wavanim::Error when the
  // sampling job refuses its inputs.
  Cost Run(const WclipSampler& clip, int count, double time, int level_of_detail);
  // Model-space joint origins of the last frame: (character, joint, xyz).
  std::span<const float> positions() const { return positions_; }

 private:
  const WaveletClip* clip_ = nullptr;  // what base_ and contexts_ are for (with its content id)
  std::uint64_t content_id_ = 0;
  ClipBasePose base_;
  std::vector<SamplingContext> contexts_;
  std::vector<Transform> local_, model_;
  std::vector<float> positions_;
};

}  // namespace wavanim

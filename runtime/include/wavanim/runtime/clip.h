// An uncompressed clip: n frames, uniformly sampled, of every animated channel
// of a skeleton. Channel-major storage (one contiguous float signal per channel)
// because every consumer downstream (unwrapping, wavelets, selection) works per
// channel.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wavanim/runtime/skeleton.h"

namespace wavanim {

class Clip {
 public:
  std::shared_ptr<const Skeleton> skeleton;
  double sample_rate = 30.0;  // frames per second
  int frame_count = 0;
  // samples[c * frame_count + f]: channel c at frame f. Metres, radians, or
  // quaternion components, as the channel's type says.
  std::vector<float> samples;

  int channel_count() const { return skeleton ? skeleton->channel_count() : 0; }
  double duration() const { return frame_count > 1 ? (frame_count - 1) / sample_rate : 0.0; }

  std::span<const float> channel(int c) const {
    return {samples.data() + static_cast<std::size_t>(c) * frame_count, static_cast<std::size_t>(frame_count)};
  }
  std::span<float> channel(int c) {
    return {samples.data() + static_cast<std::size_t>(c) * frame_count, static_cast<std::size_t>(frame_count)};
  }
  float value(int c, int f) const { return samples[static_cast<std::size_t>(c) * frame_count + f]; }
  // Channel 0 at frame f, the start of a frame's strided values (stride
  // frame_count); null for a clip without channels.
  const float* frame_samples(int f) const { return samples.empty() ? nullptr : samples.data() + f; }

  // Every channel's value at one frame, in channel order (one pose vector;
  // allocates: for tools and tests, not the per-frame path).
  std::vector<float> FrameValues(int frame) const;

  // Resizes `samples` for the skeleton's channel count and `frames`.
  void Allocate(int frames);

  // Empty when the sizes agree, the rate is positive and finite and every sample
  // is finite; otherwise a description of the first problem.
  std::string Validate() const;
};

}  // namespace wavanim

#include "wavanim/runtime/clip.h"

#include <cmath>

namespace wavanim {

void Clip::Allocate(int frames) {
  frame_count = frames;
  samples.assign(static_cast<std::size_t>(channel_count()) * static_cast<std::size_t>(frames), 0.0f);
}

std::vector<float> Clip::FrameValues(int frame) const {
  std::vector<float> values(static_cast<std::size_t>(channel_count()));
  for (int c = 0; c < channel_count(); ++c) values[static_cast<std::size_t>(c)] = value(c, frame);
  return values;
}

std::string Clip::Validate() const {
  if (!skeleton) return "clip has no skeleton";
  if (!(std::isfinite(sample_rate) && sample_rate > 0.0)) return "sample rate must be positive and finite";
  if (frame_count < 1) return "clip has no frames";
  if (samples.size() != static_cast<std::size_t>(channel_count()) * static_cast<std::size_t>(frame_count))
    return "sample count does not match channels x frames";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i])) {
      const int c = static_cast<int>(i / frame_count);
      return "channel " + std::to_string(c) + " has a non-finite value at frame " + std::to_string(i % frame_count);
    }
  }
  return {};
}

}  // namespace wavanim

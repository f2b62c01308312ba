#include "wavanim/base/input_limits.h"

#include <cmath>

#include "wavanim/base/error.h"
#include "wavanim/base/number_format.h"

namespace wavanim {

std::string SampleRateProblem(double rate) {
  if (std::isfinite(rate) && rate >= kMinSampleRate && rate <= kMaxSampleRate) return {};
  std::string text;
  if (std::isfinite(rate)) AppendNumber(text, rate);
  else text = std::isnan(rate) ? "NaN" : "infinite";
  return "sample rate " + text + " Hz is outside [0.001, 10000] Hz";
}

void CheckFrameCount(long long frames, long long channels, const InputLimits& limits, const std::string& file,
                     const std::string& where) {
  if (frames < 1) throw ImportError(file, where, "the clip has no frames (" + std::to_string(frames) + ")");
  if (frames > limits.max_frames)
    throw ImportError(file, where, std::to_string(frames) + " frames is over the cap of " + std::to_string(limits.max_frames) +
                                       " (--max-frames)");
  if (channels > 0 && static_cast<std::uint64_t>(frames) > limits.max_values / static_cast<std::uint64_t>(channels))
    throw ImportError(file, where, std::to_string(frames) + " frames x " + std::to_string(channels) +
                                       " channels is over the cap of " + std::to_string(limits.max_values) +
                                       " samples (lower --max-frames or split the clip)");
}

void CheckJointCount(long long joints, const InputLimits& limits, const std::string& file, const std::string& where) {
  if (joints > limits.max_joints)
    throw ImportError(file, where, "more than " + std::to_string(limits.max_joints) + " joints (--max-joints)");
}

}  // namespace wavanim

// Caps on what the importers accept from an untrusted file, so that memory and
// time stay bounded and linear in the input (docs/security.md). Every cap has a
// command-line flag; a file over a cap is refused with a message naming it.
#pragma once

#include <cstdint>
#include <string>

namespace wavanim {

struct InputLimits {
  std::uint64_t max_file_bytes = std::uint64_t{512} << 20;  // --max-input-mb 512: read whole, so this bounds reading
  long long max_frames = 1'000'000;                          // --max-frames: 2.3 h at 120 Hz; also caps glTF resampling
  long long max_joints = 65'536;                             // --max-joints
  std::uint64_t max_values = std::uint64_t{64} << 20;        // frames x channels: 256 MB of float samples
};

// Sample rates a clip may have, in Hz: (0, 10 kHz] as the issue of record asks,
// bounded below so that a clip's duration stays finite in float seconds.
inline constexpr double kMinSampleRate = 1e-3;
inline constexpr double kMaxSampleRate = 1e4;

// Empty when `rate` is in [kMinSampleRate, kMaxSampleRate]; otherwise what is wrong.
std::string SampleRateProblem(double rate);

// Throws ImportError(file, where, ...) when frames or joints or frames x channels
// exceed `limits`, naming the cap and its flag.
void CheckFrameCount(long long frames, long long channels, const InputLimits& limits, const std::string& file,
                     const std::string& where);
void CheckJointCount(long long joints, const InputLimits& limits, const std::string& file, const std::string& where);

}  // namespace wavanim

// What every fuzz target checks of a clip an importer accepted: the
// invariants docs/security.md promises, so that a violation is a finding
// (__builtin_trap), not only a crash.
#pragma once

#include <cmath>
#include <string>
#include <string_view>

#include "wavanim/base/error.h"
#include "wavanim/bake/imported_clip.h"
#include "wavanim/base/input_limits.h"

namespace wavanim::fuzz {

// Caps small enough that every input runs in milliseconds; the caps'
// own checks are then on the fuzzed path too.
inline ImportOptions FuzzOptions() {
  ImportOptions options;
  options.limits.max_frames = 20'000;
  options.limits.max_joints = 30'000;
  options.limits.max_values = 1 << 22;
  options.limits.max_file_bytes = 1 << 20;
  return options;
}

inline void CheckClip(const ImportedClip& imported, const ImportOptions& options) {
  const Clip& clip = imported.clip;
  if (!clip.Validate().empty()) __builtin_trap();
  if (clip.frame_count < 1 || clip.frame_count > options.limits.max_frames) __builtin_trap();
  if (!SampleRateProblem(clip.sample_rate).empty()) __builtin_trap();
  if (clip.skeleton->joint_count() < 1 || clip.skeleton->joint_count() > options.limits.max_joints) __builtin_trap();
  if (static_cast<std::uint64_t>(clip.frame_count) * clip.channel_count() > options.limits.max_values) __builtin_trap();
  for (int c = 0; c < clip.channel_count(); ++c)
    for (const float v : clip.channel(c))
      if (!std::isfinite(v)) __builtin_trap();
}

// An error message is one line of bounded length that names the file.
inline void CheckError(const Error& e, std::string_view file) {
  const std::string_view what = e.what();
  if (what.size() > 2000 || what.find('\n') != std::string_view::npos) __builtin_trap();
  if (!file.empty() && what.find(file) == std::string_view::npos) __builtin_trap();
}

}  // namespace wavanim::fuzz

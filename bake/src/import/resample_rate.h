// The rate a keyed animation (glTF, FBX, Collada) is resampled at, shared by
// those importers (docs/formats.md#gltf: resampling).
#pragma once

#include <string>

namespace wavanim {

// `requested` (--gltf-fps) when positive, else `densest` (the highest key
// rate of the animation's tracks, (keys - 1) / (last - first); 0 without
// any: 30 Hz) snapped to a whole number of Hz within 0.1 % and clamped to
// [0.01, 480] Hz. Throws ImportError naming `file` for a rate the caps refuse.
double ResampleRate(double requested, double densest, const std::string& file);

}  // namespace wavanim

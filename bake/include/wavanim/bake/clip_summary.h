// The facts `wavanim inspect` prints about an imported clip, as JSON.
#pragma once

#include <string>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

// {"format", "path", "joints", "frames", "sample_rate", "duration_s",
//  "channels", "animated_channels", "unit": {"name", "metres", "reason"}, ...}
// A channel is animated when its value changes over the clip.
std::string ClipSummaryJson(const ImportedClip& clip);

// Channels whose samples are not all equal.
int CountAnimatedChannels(const Clip& clip);

}  // namespace wavanim

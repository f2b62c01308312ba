// Writes a clip's annotation section (docs/format.md#annotations): events and
// sync markers in time order, and the baked root-motion track.
#pragma once

#include <string>
#include <vector>

#include "wavanim/bake/annotated_event.h"

namespace wavanim {

// The section for a clip of `frame_count` frames at `sample_rate`: events sorted by time (ties
// keep their order), each name once in the name table; `root_motion_clip`
// is a baked one-joint .wclip (packed or resident) or empty. Throws
// wavanim::Error for a time outside [0, duration], an empty or over-long name,
// or more than 65535 events. Empty events and no track give an empty string.
std::string WriteAnnotationSection(std::vector<AnnotatedEvent> events, int frame_count, float sample_rate,
                                   const std::string& root_motion_clip);

}  // namespace wavanim

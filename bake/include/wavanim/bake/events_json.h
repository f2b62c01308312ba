// Clip events from a JSON file beside the clip (`wavanim bake --events
// FILE.json`), for pipelines whose events come from a game's data rather than
// the animation file:
//   {"events": [{"time": 0.42, "name": "footstep"}, {"time": 1.1, "name": "foot_down_l", "kind": "sync"}]}
// "kind" is "event" (the default) or "sync" (a sync marker).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "wavanim/bake/codec/clip_annotation_writer.h"

namespace wavanim {

// Throws wavanim::ImportError naming the file and the JSON path of the first
// problem: not JSON, no "events" array, a time that is not a finite number
// >= 0, a name that is empty or longer than 255 bytes, an unknown kind, more
// than 65535 events. Times past the clip's end are the bake's to refuse.
std::vector<AnnotatedEvent> ParseEventsJson(std::string_view text, const std::string& file);
std::vector<AnnotatedEvent> ReadEventsJson(const std::string& path);

}  // namespace wavanim

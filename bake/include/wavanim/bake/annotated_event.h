// An event or sync marker of a clip as the bake sees it: from the source file
// (glTF animation extras), a sidecar file (events_json.h) or the bake itself
// (foot_markers.h), before it is written into the asset
// (clip_annotation_writer.h).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "wavanim/runtime/clip_annotations.h"

namespace wavanim {

struct AnnotatedEvent {
  double time = 0.0;  // seconds
  std::string name;
  ClipEventKind kind = ClipEventKind::kEvent;
};

// How files name the kinds ("event", "sync": the events JSON, glTF extras).
const char* EventKindName(ClipEventKind kind);
std::optional<ClipEventKind> EventKindFromName(std::string_view name);

// Empty when `name` can name an event (1 to 255 bytes, the asset's limit), else why not.
std::string EventNameProblem(std::string_view name);

}  // namespace wavanim

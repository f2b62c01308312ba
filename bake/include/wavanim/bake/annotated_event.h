// An event or sync marker of a clip as the bake sees it: from the source file
// (glTF animation extras), a sidecar file (events_json.h) or the bake itself
// (foot_markers.h), before it is written into the asset
// (clip_annotation_writer.h).
#pragma once

#include <string>

#include "wavanim/runtime/clip_annotations.h"

namespace wavanim {

struct AnnotatedEvent {
  double time = 0.0;  // seconds
  std::string name;
  ClipEventKind kind = ClipEventKind::kEvent;
};

}  // namespace wavanim

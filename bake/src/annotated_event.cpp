#include "wavanim/bake/annotated_event.h"

namespace wavanim {

const char* EventKindName(ClipEventKind kind) { return kind == ClipEventKind::kSyncMarker ? "sync" : "event"; }

std::optional<ClipEventKind> EventKindFromName(std::string_view name) {
  if (name == "event") return ClipEventKind::kEvent;
  if (name == "sync") return ClipEventKind::kSyncMarker;
  return std::nullopt;
}

std::string EventNameProblem(std::string_view name) {
  if (name.empty() || name.size() > wclip::kMaxEventNameLength) return "a name has 1 to 255 bytes";
  return {};
}

}  // namespace wavanim

#include "wavanim/bake/codec/clip_annotation_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "wavanim/base/error.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

std::string WriteAnnotationSection(std::vector<AnnotatedEvent> events, int frame_count, float sample_rate, const std::string& root_motion_clip) {
  using namespace wclip;
  if (events.empty() && root_motion_clip.empty()) return {};
  // The duration as the reader computes it, in float.
  const float duration = frame_count > 1 ? static_cast<float>(frame_count - 1) / sample_rate : 0.0f;
  if (events.size() > 0xFFFF) throw Error("annotations: " + std::to_string(events.size()) + " events, the format holds 65535");
  std::stable_sort(events.begin(), events.end(), [](const AnnotatedEvent& a, const AnnotatedEvent& b) { return a.time < b.time; });
  std::string names;
  std::map<std::string, std::uint32_t> name_offset;
  std::vector<EventEntry> entries;
  for (const AnnotatedEvent& e : events) {
    if (!std::isfinite(e.time) || e.time < 0.0 || e.time > duration + 1e-6)
      throw Error("annotations: event '" + ElideForMessage(e.name, 80) + "' at " + std::to_string(e.time) + " s lies outside the clip's [0, " +
                  std::to_string(duration) + "] s");
    if (std::string problem = EventNameProblem(e.name); !problem.empty())
      throw Error("annotations: " + problem + " ('" + ElideForMessage(e.name, 80) + "')");
    auto [it, inserted] = name_offset.emplace(e.name, static_cast<std::uint32_t>(names.size()));
    if (inserted) names += e.name;
    EventEntry entry{};
    entry.time = std::min(static_cast<float>(e.time), duration);
    entry.name_offset = it->second;
    entry.name_length = static_cast<std::uint16_t>(e.name.size());
    entry.kind = static_cast<std::uint8_t>(e.kind);
    entries.push_back(entry);
  }
  AnnotationHeader h{};
  h.version = kAnnotationVersion;
  h.event_count = static_cast<std::uint16_t>(entries.size());
  h.name_bytes = static_cast<std::uint32_t>(names.size());
  h.root_motion_size = static_cast<std::uint32_t>(root_motion_clip.size());
  h.size = static_cast<std::uint32_t>(AnnotationSectionSize(h.event_count, h.name_bytes, h.root_motion_size));
  std::string out(h.size, '\0');
  std::memcpy(out.data(), &h, sizeof h);
  if (!entries.empty()) std::memcpy(out.data() + sizeof h, entries.data(), sizeof(EventEntry) * entries.size());
  std::memcpy(out.data() + sizeof h + sizeof(EventEntry) * entries.size(), names.data(), names.size());
  if (!root_motion_clip.empty())
    std::memcpy(out.data() + RootMotionOffset(h.event_count, h.name_bytes), root_motion_clip.data(), root_motion_clip.size());
  return out;
}

}  // namespace wavanim

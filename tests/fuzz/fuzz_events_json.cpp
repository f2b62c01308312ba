// libFuzzer: the events JSON reader (bake --events). Every input is either
// read into events with finite times >= 0 and names of 1 to 255 bytes, or
// refused with an ImportError naming the file; events that read are written
// into an annotation section, which must then validate.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "wavanim/bake/events_json.h"
#include "wavanim/base/error.h"
#include "wavanim/runtime/wavelet_clip_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const std::vector<wavanim::AnnotatedEvent> events = wavanim::ParseEventsJson(text, "fuzz.json");
    for (const wavanim::AnnotatedEvent& e : events)
      if (!std::isfinite(e.time) || e.time < 0.0 || e.name.empty() || e.name.size() > 255) __builtin_trap();
    try {
      // A clip of 10 s at 30 Hz: events past its end are refused by the writer.
      const std::string section = wavanim::WriteAnnotationSection(events, 301, 30.0f, "");
      if (!section.empty()) {
        struct alignas(16) Block { std::byte b[16]; };
        std::vector<Block> aligned((section.size() + 15) / 16);
        std::memcpy(aligned.data(), section.data(), section.size());
        wavanim::ClipAnnotations annotations;
        if (!wavanim::ClipAnnotations::Parse({reinterpret_cast<const std::byte*>(aligned.data()), section.size()}, 301, 30.0f, &annotations).empty())
          __builtin_trap();
        if (annotations.event_count() != static_cast<int>(events.size())) __builtin_trap();
      }
    } catch (const wavanim::Error& e) {
      if (std::string_view(e.what()).find("annotations:") == std::string_view::npos) __builtin_trap();
    }
  } catch (const wavanim::ImportError& e) {
    if (std::string_view(e.what()).find("fuzz.json") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}

#include "wavanim/bake/events_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim {

std::vector<AnnotatedEvent> ParseEventsJson(std::string_view text, const std::string& file) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw ImportError(file, "", std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("events") || !doc["events"].is_array()) throw ImportError(file, "", "expected an object with an \"events\" array");
  const nlohmann::json& list = doc["events"];
  if (list.size() > 0xFFFF) throw ImportError(file, "events", "more than 65535 events");
  std::vector<AnnotatedEvent> events;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "events[" + std::to_string(i) + "]";
    const nlohmann::json& e = list[i];
    if (!e.is_object()) throw ImportError(file, where, "expected an object");
    if (!e.contains("time") || !e["time"].is_number() || !std::isfinite(e["time"].get<double>()) || e["time"].get<double>() < 0.0)
      throw ImportError(file, where + ".time", "expected a finite number of seconds >= 0");
    if (!e.contains("name") || !e["name"].is_string()) throw ImportError(file, where + ".name", "expected a string");
    AnnotatedEvent event;
    event.time = e["time"].get<double>();
    event.name = e["name"].get<std::string>();
    if (std::string problem = EventNameProblem(event.name); !problem.empty()) throw ImportError(file, where + ".name", problem);
    if (e.contains("kind")) {
      const std::optional<ClipEventKind> kind = EventKindFromName(e["kind"].is_string() ? e["kind"].get<std::string>() : std::string());
      if (!kind) throw ImportError(file, where + ".kind", "expected \"event\" or \"sync\"");
      event.kind = *kind;
    }
    events.push_back(std::move(event));
  }
  return events;
}

std::vector<AnnotatedEvent> ReadEventsJson(const std::string& path) { return ParseEventsJson(ReadFileBytes(path, 16u << 20), path); }

}  // namespace wavanim

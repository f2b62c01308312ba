#include "wavanim/bake/foot_markers.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace wavanim {

namespace {

std::string MarkerName(const std::string& joint) {
  std::string lower(joint);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (const std::size_t colon = lower.rfind(':'); colon != std::string::npos) lower = lower.substr(colon + 1);  // "mixamorig:leftfoot"
  const auto ends = [&](const char* s) { return lower.ends_with(s); };
  if (lower.starts_with("left") || lower.starts_with("l_") || ends("_l") || ends(".l") || (lower.size() > 1 && lower[0] == 'l' && lower.find("foot") == 1))
    return "foot_down_l";
  if (lower.starts_with("right") || lower.starts_with("r_") || ends("_r") || ends(".r") || (lower.size() > 1 && lower[0] == 'r' && lower.find("foot") == 1))
    return "foot_down_r";
  return "foot_down_" + joint;
}

}  // namespace

std::vector<AnnotatedEvent> DetectFootDownMarkers(const Clip& clip, const std::vector<int>& feet, const FootContactOptions& options,
                                                  int min_frames) {
  std::vector<AnnotatedEvent> markers;
  const int n = clip.frame_count;
  if (n < 2) return markers;
  const std::vector<std::vector<bool>> contact = FootContactFrames(clip, feet, options);
  for (std::size_t f = 0; f < feet.size(); ++f) {
    const std::vector<bool>& c = contact[f];
    if (std::all_of(c.begin(), c.end(), [](bool b) { return b; })) continue;  // never lifts: no landing
    for (int t = 0; t < n; ++t) {
      if (!c[static_cast<std::size_t>(t)] || c[static_cast<std::size_t>((t + n - 1) % n)]) continue;  // not a landing
      int length = 0;
      while (length < n && c[static_cast<std::size_t>((t + length) % n)]) ++length;
      if (length < min_frames) continue;
      markers.push_back({t / clip.sample_rate, MarkerName(clip.skeleton->joints[static_cast<std::size_t>(feet[f])].name), ClipEventKind::kSyncMarker});
    }
  }
  std::stable_sort(markers.begin(), markers.end(), [](const AnnotatedEvent& a, const AnnotatedEvent& b) { return a.time < b.time; });
  return markers;
}

}  // namespace wavanim

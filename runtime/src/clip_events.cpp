#include "wavanim/runtime/clip_events.h"

#include <cmath>

namespace wavanim {

namespace {

// The clip's sync markers, by index among them: the first kIndexed found in
// one pass (clips hold a few per cycle), any beyond by a scan.
struct SyncMarkers {
  static constexpr int kIndexed = 64;
  const ClipAnnotations* annotations;
  int count = 0;
  int index[kIndexed];
  explicit SyncMarkers(const ClipAnnotations& a) : annotations(&a) {
    for (int i = 0; i < a.event_count(); ++i) {
      if (a.event(i).kind != ClipEventKind::kSyncMarker) continue;
      if (count < kIndexed) index[count] = i;
      ++count;
    }
  }
  ClipEvent at(int k) const {
    if (k < kIndexed) return annotations->event(index[k]);
    for (int i = 0, seen = 0; i < annotations->event_count(); ++i) {
      const ClipEvent e = annotations->event(i);
      if (e.kind != ClipEventKind::kSyncMarker) continue;
      if (seen++ == k) return e;
    }
    return {};
  }
};

}  // namespace

int EventsCrossed(const WaveletClip& clip, float from, float to, bool loop, std::span<ClipEvent> out) {
  const ClipAnnotations& a = clip.annotations();
  const int n = a.event_count();
  const float duration = clip.duration();
  if (n == 0 || from == to || !std::isfinite(from) || !std::isfinite(to)) return 0;
  int crossed = 0;
  const auto emit = [&](const ClipEvent& e) {
    if (crossed < static_cast<int>(out.size())) out[static_cast<std::size_t>(crossed)] = e;
    ++crossed;
  };
  if (!loop || duration <= 0.0f) {
    const float lo = std::fmin(std::fmax(std::fmin(from, to), 0.0f), duration), hi = std::fmin(std::fmax(std::fmax(from, to), 0.0f), duration);
    if (from < to) {
      for (int i = a.LowerBound(lo); i < n; ++i) {
        const ClipEvent e = a.event(i);
        if (e.time > hi) break;
        if (e.time > lo) emit(e);
      }
    } else {
      for (int i = a.LowerBound(hi) - 1; i >= 0; --i) {
        const ClipEvent e = a.event(i);
        if (e.time < lo) break;
        emit(e);
      }
    }
    return crossed;
  }
  // Looping: event i occurs at time_i + k * duration for every pass k.
  const double d = duration;
  const double lo = std::fmin(from, to), hi = std::fmax(from, to);
  const long long first = static_cast<long long>(std::floor(lo / d)), last = static_cast<long long>(std::floor(hi / d));
  if (from < to) {
    for (long long k = first; k <= last && crossed <= static_cast<int>(out.size()); ++k)
      for (int i = 0; i < n; ++i) {
        const ClipEvent e = a.event(i);
        const double t = e.time + static_cast<double>(k) * d;
        if (t > lo && t <= hi) emit(e);
      }
  } else {
    for (long long k = last; k >= first && crossed <= static_cast<int>(out.size()); --k)
      for (int i = n - 1; i >= 0; --i) {
        const ClipEvent e = a.event(i);
        const double t = e.time + static_cast<double>(k) * d;
        if (t >= lo && t < hi) emit(e);
      }
  }
  return crossed;
}

SyncPosition SyncPositionAt(const WaveletClip& clip, float time) {
  const SyncMarkers markers(clip.annotations());
  SyncPosition p;
  if (markers.count == 0) return p;
  const float duration = clip.duration();
  int k = 0;
  float begin = 0.0f, end = 0.0f;
  if (markers.at(0).time > time) {  // before the first marker: the last one, a cycle earlier
    k = markers.count - 1;
    begin = markers.at(k).time - duration;
    end = markers.at(0).time;
  } else {
    for (int i = 0; i < markers.count; ++i)
      if (markers.at(i).time <= time) k = i;
    begin = markers.at(k).time;
    end = k + 1 < markers.count ? markers.at(k + 1).time : markers.at(0).time + duration;
  }
  p.marker = k;
  p.fraction = end > begin ? std::fmin(std::fmax((time - begin) / (end - begin), 0.0f), 1.0f) : 0.0f;
  return p;
}

float SyncedTime(const WaveletClip& leader, float leader_time, const WaveletClip& follower, float follower_time) {
  const SyncPosition at = SyncPositionAt(leader, leader_time);
  const SyncMarkers lead(leader.annotations()), follow(follower.annotations());
  if (at.marker < 0 || follow.count == 0) return follower_time;
  const std::string_view previous = lead.at(at.marker).name, next = lead.at((at.marker + 1) % lead.count).name;
  const float duration = follower.duration();
  float best = follower_time, best_distance = INFINITY;
  for (int j = 0; j < follow.count; ++j) {
    const int j_next = (j + 1) % follow.count;
    if (follow.at(j).name != previous || follow.at(j_next).name != next) continue;
    const float begin = follow.at(j).time;
    float end = follow.at(j_next).time;
    if (j_next <= j) end += duration;
    float t = begin + at.fraction * (end - begin);
    if (duration > 0.0f) t = std::fmod(t, duration);
    float distance = std::fabs(t - follower_time);
    if (duration > 0.0f) distance = std::fmin(distance, duration - distance);
    if (distance < best_distance) best = t, best_distance = distance;
  }
  return best;
}

}  // namespace wavanim

// Events and sync markers of a clip (clip_annotations.h) during playback
// (docs/runtime.md#events): which were crossed between two sample times, and
// where a clip is in the phase its sync markers define, for sync groups
// (clips of a blend space played in step, as engines play walk, jog and run).
// Allocation-free.
#pragma once

#include <span>
#include <string_view>

#include "wavanim/runtime/clip_annotations.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

// The events crossed playing `clip` from `from` to `to` (unwrapped playback
// seconds): forward, those in (from, to] in time order; backward (to < from),
// those in [to, from) latest first. With loop every pass over the clip counts
// (an event at the end and one at the start are both crossed); without, times
// are clamped to [0, duration]. Writes the first out.size() into `out` and
// returns how many were crossed; more than out.size() means the buffer was
// short (a looping span stops counting at out.size() + 1).
int EventsCrossed(const WaveletClip& clip, float from, float to, bool loop, std::span<ClipEvent> out);

// Where `time` (in [0, duration]) lies among the clip's sync markers: the last
// marker at or before it (cyclically: before the first marker, the last one)
// and the fraction of the way to the next. marker = -1 without sync markers.
struct SyncPosition {
  int marker = -1;      // index among the clip's sync markers (not all events)
  float fraction = 0.0f;
};
SyncPosition SyncPositionAt(const WaveletClip& clip, float time);

// The time on `follower` at the leader's sync position: between a follower
// marker pair with the same names as the leader's pair (previous, next), at
// the same fraction; of the matching pairs, the one nearest (cyclically) to
// `follower_time`, so that playback stays continuous. Returns follower_time
// when the clips share no such pair.
float SyncedTime(const WaveletClip& leader, float leader_time, const WaveletClip& follower, float follower_time);

}  // namespace wavanim

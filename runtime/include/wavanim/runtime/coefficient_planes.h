// The packed payload of a .wclip: coefficient planes (docs/format.md#planes).
//
// The sampler evaluates every signal of a clip at the same stored frame with
// the same synthesis row (wavelet_synthesis.h): the same coefficient
// positions, the same weights. So the payload is laid out position-major:
// each signal has one lane size b in {4, 2, 1} bytes, the smallest that holds
// its widest segment (1: width <= 8, 2: <= 16, 4: <= 24; all widths 0 stores
// nothing), and for each segment s (0 = approximation, 1..L = d_L..d_1) and
// each lane size a plane whose row i holds coefficient i of the segment for
// every signal of that size. A row term of the synthesis is then one
// contiguous run of small integers multiplied by one weight: vectorisable,
// and a whole pose touches a few dozen cache lines instead of one per
// coefficient. As a signal keeps its lane in every segment, the sampler sums
// all segments of a lane size into one accumulator (the segment gains folded
// into the row weights) and moves each signal's value out of it once.
//
// Lane values: a detail coefficient q is stored as is (signed); an
// approximation coefficient as q - bias - 2^(w-1), so every lane value lies
// in [-2^(w-1), 2^(w-1)) for its segment's width w (0 when w = 0). The
// approximation's offset bias + 2^(w-1) is added once per signal
// (ApproximationOffset): the approximation weights of every synthesis row
// sum to 1.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim::wclip {

// Plane order within a segment: 4-byte lanes, then 2-byte, then 1-byte.
inline constexpr int kLaneSizeCount = 3;
inline constexpr int kLaneSizes[kLaneSizeCount] = {4, 2, 1};

// Index into kLaneSizes of the lane that holds width w, or -1 for width 0.
constexpr int LaneClass(int width) { return width == 0 ? -1 : width <= 8 ? 2 : width <= 16 ? 1 : 0; }

// The lane size class that holds a signal's widest segment (-1: every
// segment has width 0, the signal stores no lanes). PlaneLayout may widen it.
inline int WidestLaneClass(const AnimatedEntry& e, int segments) {
  int widest = 0;
  for (int s = 0; s < segments; ++s) widest = widest > e.width[s] ? widest : e.width[s];
  return LaneClass(widest);
}

// A lane size with fewer signals than this joins the next wider size that
// has signals: each lane size in use costs the sampler a fixed overhead per
// sample (its passes and its move into the values) worth more than the few
// bytes the narrower lanes would save.
inline constexpr std::uint32_t kMinLanesPerSize = 8;

// The integer added back to an approximation lane value: q = lane + offset.
inline std::int64_t ApproximationOffset(const AnimatedEntry& e) {
  return static_cast<std::int64_t>(e.approximation_bias) + (e.width[0] ? std::int64_t{1} << (e.width[0] - 1) : 0);
}

struct Plane {
  std::uint32_t offset = 0;      // bytes from the payload start, 16-byte aligned
  std::uint32_t lanes = 0;       // signals of its lane size (row stride = lanes * lane_bytes), the same in every segment
  std::uint32_t first_lane = 0;  // the first lane table entry of its lane size, the same in every segment
  std::uint32_t lane_bytes = 0;
};

// Where everything in a packed payload lies; a function of the widths alone.
// The sampler keeps a clip's decoded values in value order: the signals with
// lanes in lane order (value position = lane), then the signals without, in
// increasing animated index. Moving a lane size's sums into the values is
// then one contiguous loop.
//
// Payload, each part 16-byte aligned:
//   lane table   u16 per lane: its animated signal; lane size 4, then 2, then 1,
//                each in increasing animated index (one entry per signal that
//                stores lanes: a lane is a signal's column in every segment)
//   positions    u16 per animated signal: its value position
//   lane scales  f32 per lane: LaneScale (its signal's step)
//   bases        f32 per value position: ApproximationBase of its signal
//   the planes   in order (segment, then lane size)
//   kPayloadPadding zero bytes.
// The positions, scales and bases are derived values, stored so that the
// sampler reads them contiguously; Load checks them bit for bit.
struct PlaneLayout {
  int segments = 0;
  Plane plane[kMaxSegments][kLaneSizeCount];
  std::uint32_t lane_count = 0;
  std::uint32_t max_plane_lanes = 0;
  // The lane size class of a signal whose widest segment fits class c:
  // stored_class[c] (c itself, or a wider class: kMinLanesPerSize).
  int stored_class[kLaneSizeCount] = {0, 1, 2};
  std::uint32_t position_offset = 0;
  std::uint32_t lane_scale_offset = 0;
  std::uint32_t base_offset = 0;
  std::uint64_t payload_size = 0;
};

// The scale of a signal's lane: its step. A coefficient of segment s is worth
// lane * step * segment_gain[s]; the sampler puts the gains in the weights.
inline float LaneScale(const AnimatedEntry& e) { return e.step; }
// A signal's value before its lanes are added: its approximation offset
// times the approximation step.
inline float ApproximationBase(const AnimatedEntry& e, float approximation_gain) {
  return static_cast<float>(static_cast<double>(e.step) * approximation_gain * static_cast<double>(ApproximationOffset(e)));
}

// The lane size class a signal is stored in (-1: none).
inline int SignalLaneClass(const PlaneLayout& layout, const AnimatedEntry& e) {
  const int c = WidestLaneClass(e, layout.segments);
  return c < 0 ? -1 : layout.stored_class[c];
}

// segment_begin[s] for s = 0..levels + 1 (WaveletClip::SegmentBegin): where
// segment s of n coefficients starts, with segment_begin[levels + 1] = n.
void SegmentBegins(int n, int levels, int* segment_begin);

// The smallest width holding every detail value q in [-2^(w-1), 2^(w-1) - 1]
// (0 when all are zero), and the width and bias of an approximation segment
// (q - bias in [0, 2^w), bias the smallest q).
int DetailWidth(const std::int32_t* q, int count);
int ApproximationWidth(const std::int32_t* q, int count, std::int32_t* bias);

// `segment_begin[s]` (s = 0..levels + 1) as WaveletClip::SegmentBegin.
// The format's layout uses kMinLanesPerSize; a test passes 1 to see every
// lane size in a case of a few signals.
PlaneLayout ComputePlaneLayout(std::span<const AnimatedEntry> animated, int levels, const int* segment_begin,
                               std::uint32_t min_lanes_per_size = kMinLanesPerSize);

// Writes the lane table, positions, lane scales and bases into a zeroed payload of
// layout.payload_size bytes (`segment_gain` as in the header: the bases use
// the approximation's).
void WriteLaneTables(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, const float* segment_gain, std::uint8_t* payload);

// Writes the coefficients q[0..n) of animated signal a (the segments one
// after another, as the forward transform leaves them) into their lanes.
// Returns false when a value does not fit the signal's width.
bool WriteSignalLanes(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, int a, const int* segment_begin,
                      const std::int32_t* q, std::uint8_t* payload);

// Reads back the coefficients of animated signal a (for tools and the
// reference decoder; the sampler reads whole rows).
void ReadSignalLanes(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, int a, const int* segment_begin,
                     const std::uint8_t* payload, std::int32_t* q);

// Checks a payload against its layout: the lane table is the canonical one,
// the positions, scales and bases are the derived values, and every lane value fits its
// signal's width. Empty when valid, else what
// is wrong (with the payload-relative byte offset).
std::string CheckPlanes(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, const int* segment_begin,
                        const float* segment_gain, const std::uint8_t* payload);

}  // namespace wavanim::wclip

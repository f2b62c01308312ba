#include "wavanim/runtime/coefficient_planes.h"

#include <algorithm>
#include <cstring>

#include "wavanim/runtime/wavelet.h"

namespace wavanim::wclip {

namespace {

// The lane of signal a in the planes of its lane size (every segment's):
// the signals of that size before it come first. -1 when it stores nothing.
int LaneOf(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, int a) {
  const int c = SignalLaneClass(layout, animated[a]);
  if (c < 0) return -1;
  int lane = 0;
  for (int b = 0; b < a; ++b) lane += SignalLaneClass(layout, animated[b]) == c;
  return lane;
}

// Value positions of the signals taken in increasing animated index: a
// signal's lane (the lanes of the larger sizes first), or after every lane
// for a signal without lanes. O(1) a signal, so Load stays linear.
class ValuePositions {
 public:
  ValuePositions(const PlaneLayout& layout, std::span<const AnimatedEntry> animated) : layout_(layout), animated_(animated) {
    for (int c = 0; c < kLaneSizeCount; ++c) next_[c] = layout.plane[0][c].first_lane;
    next_[kLaneSizeCount] = layout.lane_count;
  }
  // The position of the next signal (call for a = 0, 1, 2, ... in order).
  std::uint16_t Next(int a) {
    const int c = SignalLaneClass(layout_, animated_[a]);
    return static_cast<std::uint16_t>(next_[c >= 0 ? c : kLaneSizeCount]++);
  }

 private:
  const PlaneLayout& layout_;
  std::span<const AnimatedEntry> animated_;
  std::uint32_t next_[kLaneSizeCount + 1];
};

// Byte offset in the payload of lane `lane` of row `row` of plane `p`.
std::uint64_t LaneAt(const Plane& p, std::uint64_t row, std::uint64_t lane) { return p.offset + (row * p.lanes + lane) * p.lane_bytes; }

std::int64_t LaneRead(const std::uint8_t* p, int bytes) {
  switch (bytes) {
    case 1: return static_cast<std::int8_t>(*p);
    case 2: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    default: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
  }
}

void LaneWrite(std::uint8_t* p, int bytes, std::int64_t value) {
  const auto v = static_cast<std::int32_t>(value);
  switch (bytes) {
    case 1: *p = static_cast<std::uint8_t>(static_cast<std::int8_t>(v)); break;
    case 2: { const auto h = static_cast<std::int16_t>(v); std::memcpy(p, &h, 2); break; }
    default: std::memcpy(p, &v, 4); break;
  }
}

// The stored lane value of q, and back.
std::int64_t ToLane(const AnimatedEntry& e, int s, std::int32_t q) { return s == 0 ? q - ApproximationOffset(e) : q; }
std::int64_t FromLane(const AnimatedEntry& e, int s, std::int64_t v) { return s == 0 ? v + ApproximationOffset(e) : v; }

}  // namespace

void SegmentBegins(int n, int levels, int* begin) {
  begin[0] = 0;
  for (int s = 1; s <= levels + 1; ++s) begin[s] = wavelet::ApproximationLength(n, levels - s + 1);
  begin[levels + 1] = n;
}

int DetailWidth(const std::int32_t* q, int count) {
  std::int64_t lo = 0, hi = 0;
  for (int i = 0; i < count; ++i) lo = std::min<std::int64_t>(lo, q[i]), hi = std::max<std::int64_t>(hi, q[i]);
  if (lo == 0 && hi == 0) return 0;
  int w = 1;
  while (lo < -(std::int64_t{1} << (w - 1)) || hi > (std::int64_t{1} << (w - 1)) - 1) ++w;
  return w;
}

int ApproximationWidth(const std::int32_t* q, int count, std::int32_t* bias) {
  if (count == 0) {
    *bias = 0;
    return 0;
  }
  const auto [lo, hi] = std::minmax_element(q, q + count);
  *bias = *lo;
  const std::int64_t range = static_cast<std::int64_t>(*hi) - *lo;
  int w = 0;
  while ((std::int64_t{1} << w) - 1 < range) ++w;
  return w;
}

PlaneLayout ComputePlaneLayout(std::span<const AnimatedEntry> animated, int levels, const int* segment_begin, std::uint32_t min_lanes_per_size) {
  PlaneLayout layout;
  layout.segments = levels + 1;
  std::uint32_t lanes[kLaneSizeCount] = {}, first_lane[kLaneSizeCount] = {};
  for (const AnimatedEntry& e : animated)
    if (const int c = WidestLaneClass(e, layout.segments); c >= 0) ++lanes[c];
  // Narrowest first: a size with too few signals joins the next wider one in use.
  for (int c = kLaneSizeCount - 1; c > 0; --c) {
    if (lanes[c] == 0 || lanes[c] >= min_lanes_per_size) continue;
    int wider = c - 1;
    while (wider > 0 && lanes[wider] == 0) --wider;
    if (lanes[wider] == 0) continue;  // no wider size in use
    lanes[wider] += lanes[c];
    lanes[c] = 0;
    for (int& stored : layout.stored_class)
      if (stored == c) stored = wider;
  }
  for (int c = 0; c < kLaneSizeCount; ++c) {
    first_lane[c] = layout.lane_count;
    layout.lane_count += lanes[c];
    layout.max_plane_lanes = std::max(layout.max_plane_lanes, lanes[c]);
  }
  for (int s = 0; s < layout.segments; ++s)
    for (int c = 0; c < kLaneSizeCount; ++c) {
      Plane& p = layout.plane[s][c];
      p.lane_bytes = static_cast<std::uint32_t>(kLaneSizes[c]);
      p.lanes = lanes[c];
      p.first_lane = first_lane[c];
    }
  std::uint64_t at = AlignSection(std::uint64_t{2} * layout.lane_count);
  layout.position_offset = static_cast<std::uint32_t>(at);
  at = AlignSection(at + std::uint64_t{2} * animated.size());
  layout.lane_scale_offset = static_cast<std::uint32_t>(at);
  at = AlignSection(at + std::uint64_t{4} * layout.lane_count);
  layout.base_offset = static_cast<std::uint32_t>(at);
  at = AlignSection(at + std::uint64_t{4} * animated.size());
  for (int s = 0; s < layout.segments; ++s)
    for (int c = 0; c < kLaneSizeCount; ++c) {
      Plane& p = layout.plane[s][c];
      p.offset = static_cast<std::uint32_t>(at);
      at = AlignSection(at + std::uint64_t{p.lanes} * p.lane_bytes * static_cast<std::uint64_t>(segment_begin[s + 1] - segment_begin[s]));
    }
  layout.payload_size = at + kPayloadPadding;
  return layout;
}

void WriteLaneTables(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, const float* segment_gain, std::uint8_t* payload) {
  std::uint32_t lane = 0;
  for (int c = 0; c < kLaneSizeCount; ++c)
    for (std::size_t a = 0; a < animated.size(); ++a)
      if (SignalLaneClass(layout, animated[a]) == c) {
        const auto index = static_cast<std::uint16_t>(a);
        const float scale = LaneScale(animated[a]);
        std::memcpy(payload + 2 * lane, &index, 2);
        std::memcpy(payload + layout.lane_scale_offset + 4 * lane, &scale, 4);
        ++lane;
      }
  ValuePositions positions(layout, animated);
  for (std::size_t a = 0; a < animated.size(); ++a) {
    const std::uint16_t position = positions.Next(static_cast<int>(a));
    const float base = ApproximationBase(animated[a], segment_gain[0]);
    std::memcpy(payload + layout.position_offset + 2 * a, &position, 2);
    std::memcpy(payload + layout.base_offset + 4 * std::size_t{position}, &base, 4);
  }
}

bool WriteSignalLanes(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, int a, const int* segment_begin,
                      const std::int32_t* q, std::uint8_t* payload) {
  const AnimatedEntry& e = animated[a];
  const int lane = LaneOf(layout, animated, a), c = SignalLaneClass(layout, e);
  for (int s = 0; s < layout.segments; ++s) {
    const int w = e.width[s];
    const std::int64_t lo = w ? -(std::int64_t{1} << (w - 1)) : 0, hi = w ? (std::int64_t{1} << (w - 1)) - 1 : 0;
    for (int i = segment_begin[s]; i < segment_begin[s + 1]; ++i) {
      const std::int64_t v = ToLane(e, s, q[i]);
      if (v < lo || v > hi) return false;
      if (lane < 0) continue;
      const Plane& p = layout.plane[s][c];
      const std::uint64_t row = static_cast<std::uint64_t>(i - segment_begin[s]);
      LaneWrite(payload + LaneAt(p, row, static_cast<std::uint64_t>(lane)), static_cast<int>(p.lane_bytes), v);
    }
  }
  return true;
}

void ReadSignalLanes(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, int a, const int* segment_begin,
                     const std::uint8_t* payload, std::int32_t* q) {
  const AnimatedEntry& e = animated[a];
  const int lane = LaneOf(layout, animated, a), c = SignalLaneClass(layout, e);
  for (int s = 0; s < layout.segments; ++s) {
    for (int i = segment_begin[s]; i < segment_begin[s + 1]; ++i) {
      std::int64_t v = 0;
      if (lane >= 0) {
        const Plane& p = layout.plane[s][c];
        const std::uint64_t row = static_cast<std::uint64_t>(i - segment_begin[s]);
        v = LaneRead(payload + LaneAt(p, row, static_cast<std::uint64_t>(lane)), static_cast<int>(p.lane_bytes));
      }
      q[i] = static_cast<std::int32_t>(FromLane(e, s, v));
    }
  }
}

std::string CheckPlanes(const PlaneLayout& layout, std::span<const AnimatedEntry> animated, const int* segment_begin,
                        const float* segment_gain, const std::uint8_t* payload) {
  auto same_float = [payload](std::uint64_t at, float expected) { return std::memcmp(payload + at, &expected, 4) == 0; };
  ValuePositions positions(layout, animated);
  for (std::size_t a = 0; a < animated.size(); ++a) {
    const std::uint16_t expected = positions.Next(static_cast<int>(a));
    std::uint16_t position;
    std::memcpy(&position, payload + layout.position_offset + 2 * a, 2);
    if (position != expected)
      return "payload byte " + std::to_string(layout.position_offset + 2 * a) + ": value position of animated signal " + std::to_string(a) + " is " +
             std::to_string(position) + ", expected " + std::to_string(expected);
    if (!same_float(layout.base_offset + 4 * std::size_t{position}, ApproximationBase(animated[a], segment_gain[0])))
      return "payload byte " + std::to_string(layout.base_offset + 4 * std::size_t{position}) + ": base of animated signal " + std::to_string(a) +
             " is not its derived value";
  }
  std::uint32_t lane = 0;
  for (int c = 0; c < kLaneSizeCount; ++c) {
    std::uint32_t j = 0;  // the lane's column in the planes of size c
    for (std::size_t a = 0; a < animated.size(); ++a) {
      if (SignalLaneClass(layout, animated[a]) != c) continue;
      std::uint16_t index;
      std::memcpy(&index, payload + 2 * lane, 2);
      if (index != a)
        return "payload byte " + std::to_string(2 * lane) + ": lane table entry " + std::to_string(lane) + " is " + std::to_string(index) +
               ", expected animated signal " + std::to_string(a);
      if (!same_float(layout.lane_scale_offset + 4 * lane, LaneScale(animated[a])))
        return "payload byte " + std::to_string(layout.lane_scale_offset + 4 * lane) + ": scale of lane " + std::to_string(lane) + " is not its derived value";
      for (int s = 0; s < layout.segments; ++s) {
        const Plane& p = layout.plane[s][c];
        const std::uint64_t rows = static_cast<std::uint64_t>(segment_begin[s + 1] - segment_begin[s]);
        const int w = animated[a].width[s];
        const std::int64_t lo = w ? -(std::int64_t{1} << (w - 1)) : 0, hi = w ? (std::int64_t{1} << (w - 1)) - 1 : 0;
        for (std::uint64_t i = 0; i < rows; ++i) {
          const std::uint64_t at = LaneAt(p, i, j);
          const std::int64_t v = LaneRead(payload + at, static_cast<int>(p.lane_bytes));
          if (v < lo || v > hi)
            return "payload byte " + std::to_string(at) + ": coefficient " + std::to_string(i) + " of segment " + std::to_string(s) +
                   " of animated signal " + std::to_string(a) + " does not fit its width " + std::to_string(w);
        }
      }
      ++lane, ++j;
    }
  }
  return {};
}

}  // namespace wavanim::wclip

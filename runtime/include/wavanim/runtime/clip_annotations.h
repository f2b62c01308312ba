// What a clip carries beside its joint signals (docs/format.md#annotations):
// named events and sync markers at times, and the root-motion track that a
// `bake --root-motion` split off the root joint, itself a .wclip of one joint
// (root_motion.h samples it). A view into the clip's bytes, validated when the
// clip loads; reading it allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace wavanim {

enum class ClipEventKind : std::uint8_t {
  kEvent = 0,       // a game event (a sound, a footstep effect, a hit window)
  kSyncMarker = 1,  // a phase marker for sync groups (sync_group.h), e.g. "foot_down_l"
};

struct ClipEvent {
  float time = 0.0f;  // seconds, in [0, duration]
  std::string_view name;
  ClipEventKind kind = ClipEventKind::kEvent;
};

namespace wclip {

// The section's fixed part and one event record (docs/format.md#annotations).
struct AnnotationHeader {  // 16 bytes
  std::uint32_t size;              // bytes of the whole section
  std::uint16_t version;           // kAnnotationVersion
  std::uint16_t event_count;
  std::uint32_t name_bytes;        // the name table, after the events
  std::uint32_t root_motion_size;  // bytes of the embedded root-motion .wclip; 0 without
};
struct EventEntry {  // 12 bytes
  float time;
  std::uint32_t name_offset;  // into the name table
  std::uint16_t name_length;  // 1 ... kMaxEventNameLength
  std::uint8_t kind;          // ClipEventKind
  std::uint8_t reserved;      // 0
};
static_assert(sizeof(AnnotationHeader) == 16 && sizeof(EventEntry) == 12);
inline constexpr std::uint16_t kAnnotationVersion = 1;
inline constexpr std::uint16_t kMaxEventNameLength = 255;

// Where the embedded root-motion clip starts inside the section (16-aligned).
std::uint64_t RootMotionOffset(std::uint32_t event_count, std::uint32_t name_bytes);
// The section's size for these counts.
std::uint64_t AnnotationSectionSize(std::uint32_t event_count, std::uint32_t name_bytes, std::uint32_t root_motion_size);

}  // namespace wclip

class ClipAnnotations {
 public:
  // Validates `section` (16-byte aligned) for a clip of `frame_count` frames
  // at `sample_rate`: sizes, event times (finite, in [0, duration],
  // non-decreasing), names inside the table, kinds, zero reserved fields, and
  // the embedded root-motion clip (a valid one-joint .wclip of the same frames
  // and rate, without annotations of its own). Empty on success.
  static std::string Parse(std::span<const std::byte> section, int frame_count, float sample_rate, ClipAnnotations* out);

  bool empty() const { return section_.empty(); }
  int event_count() const { return static_cast<int>(event_count_); }
  ClipEvent event(int i) const;  // i in [0, event_count()), time order
  // The first event at or after `time` (event_count() when none): a binary search.
  int LowerBound(float time) const;
  // The embedded root-motion clip's bytes (16-byte aligned), empty when none.
  std::span<const std::byte> root_motion_clip() const { return root_motion_; }
  std::span<const std::byte> bytes() const { return section_; }

 private:
  std::span<const std::byte> section_;
  const std::byte* events_ = nullptr;
  const char* names_ = nullptr;
  std::uint32_t event_count_ = 0;
  std::span<const std::byte> root_motion_;
};

}  // namespace wavanim

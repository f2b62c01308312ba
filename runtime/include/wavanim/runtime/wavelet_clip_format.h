// The .wclip binary layout (docs/format.md#wclip), shared by the baker that
// writes it and the runtime that reads it in place. Little-endian, every
// section 16-byte aligned, every offset relative to the start of the file, so
// a loaded buffer is used as is (relocatable: no pointers inside).
#pragma once

#include <cstdint>

namespace wavanim::wclip {

inline constexpr char kMagic[4] = {'W', 'C', 'L', 'P'};
inline constexpr std::uint16_t kVersion = 3;  // 2: coefficient planes; 3: one lane size per signal in every segment
inline constexpr std::uint16_t kByteOrderMark = 0xFEFF;  // bytes FF FE on disk
inline constexpr std::uint32_t kAlignment = 16;
// x rounded up to the next section boundary.
constexpr std::uint64_t AlignSection(std::uint64_t x) { return (x + kAlignment - 1) / kAlignment * kAlignment; }
inline constexpr int kMaxSegments = 8;  // approximation + up to 7 detail levels
inline constexpr int kMaxWidth = 24;    // bits per quantised coefficient
// The payload ends with this many zero bytes (the range decoder may read
// ahead of a stream's last byte).
inline constexpr std::uint32_t kPayloadPadding = 8;

// What a signal drives (the component of a joint's local transform).
enum class SignalKind : std::uint8_t {
  kTranslationX, kTranslationY, kTranslationZ,  // metres
  kEulerX, kEulerY, kEulerZ,                    // radians, unwrapped
  kRotationVectorX, kRotationVectorY, kRotationVectorZ,  // axis * angle (radians) of the local rotation
  kScaleX, kScaleY, kScaleZ,
};
inline constexpr int kSignalKindCount = 12;

// How a joint's local rotation is formed (joint table).
enum class RotationSource : std::uint8_t {
  kRest = 0,            // the skeleton's rest rotation
  kEuler = 1,           // pre * EulerToQuat(order, angles) * post; absent angles are 0
  kRotationVector = 2,  // exp of the three rotation-vector signals
};

enum HeaderFlags : std::uint8_t {
  kHasSkeleton = 1,         // a skeleton section describes the hierarchy (for tools)
  kHasFootCorrection = 2,
  // 4 was "entropy coded" (range-coded streams inside this layout); those files
  // are now the compact form below, and the bit is refused.
  kResident = 8,  // the payload is the resident form (resident_payload.h), not coefficient planes
  kHasAnnotations = 16,  // an annotation section: events, sync markers, root motion (clip_annotations.h)
};

struct Header {            // 128 bytes
  char magic[4];
  std::uint16_t version;
  std::uint16_t byte_order;
  std::uint32_t total_size;      // bytes of the whole file
  std::uint32_t checksum;        // CRC-32 of bytes [16, total_size)
  std::uint64_t skeleton_hash;   // Skeleton::LayoutHash() of the skeleton it was baked for
  std::uint64_t content_id;      // FNV-1a 64 of bytes [32, total_size): identity for caches
  std::uint32_t frame_count;     // >= 1
  float sample_rate;             // frames per second, > 0
  std::uint16_t joint_count;
  std::uint16_t signal_count;    // entries of the signal table
  std::uint16_t animated_count;  // entries of the animated table (signals + foot corrections)
  std::uint8_t levels;           // wavelet levels L (segments = L + 1 <= kMaxSegments)
  std::uint8_t flags;            // HeaderFlags
  std::uint32_t joint_table_offset;     // joint_count x JointEntry
  std::uint32_t signal_table_offset;    // signal_count x SignalEntry
  std::uint32_t animated_table_offset;  // animated_count x AnimatedEntry
  std::uint32_t payload_offset;
  std::uint32_t payload_size;           // includes kPayloadPadding zero bytes at the end
  std::uint32_t skeleton_offset;        // 0 when absent
  std::uint32_t skeleton_size;
  std::uint32_t foot_table_offset;      // foot_count x FootEntry, 0 when absent
  std::uint32_t foot_count;
  float segment_gain[kMaxSegments];     // step of segment s = animated step * segment_gain[s]
  std::uint32_t constant_table_offset;  // constant_count x float
  std::uint32_t constant_count;
  std::uint32_t annotation_offset;      // 0 when absent; the section starts with its own size
};
static_assert(sizeof(Header) == 128);

struct JointEntry {  // 4 bytes
  std::uint16_t first_signal;  // signals of a joint are contiguous in the signal table
  std::uint8_t signal_count;
  std::uint8_t rotation_source;  // RotationSource
};
static_assert(sizeof(JointEntry) == 4);

enum SignalFlags : std::uint8_t { kAnimated = 1 };

struct SignalEntry {  // 4 bytes; the joint is the one whose range of the signal table holds it
  std::uint8_t kind;    // SignalKind
  std::uint8_t flags;   // SignalFlags
  std::uint16_t index;  // kAnimated: into the animated table; else into the constant table
};
static_assert(sizeof(SignalEntry) == 4);

struct AnimatedEntry {  // 24 bytes
  float step;                 // quantisation step of segment s: step * segment_gain[s]
  std::int32_t approximation_bias;  // segment 0 value = bias + stored unsigned
  std::uint32_t reserved[2];    // 0 (held the stream offset and size of the retired entropy-coded layout)
  std::uint8_t width[kMaxSegments];  // bits of each segment's coefficients, 0..kMaxWidth:
  // detail q lies in [-2^(w-1), 2^(w-1)), approximation q - bias in [0, 2^w);
  // width 0 means every detail q is 0 (every approximation q is the bias).
};
static_assert(sizeof(AnimatedEntry) == 24);

struct FootEntry {  // 8 bytes: foot joint, and its 3 correction signals (model-space x, y, z offsets, metres)
  std::uint16_t joint;
  std::uint16_t reserved;
  std::uint32_t first_animated;
};
static_assert(sizeof(FootEntry) == 8);

// The compact form (docs/format.md#compact): what a bake writes by default, a
// range-coded file that is expanded to the packed form above when loaded
// (compact_clip.h). 48-byte header, then the range-coded table stream, the
// coefficient streams (one per block of kBlockSignals animated signals) and
// the skeleton section, byte after byte.
inline constexpr char kCompactMagic[4] = {'W', 'C', 'L', 'Z'};
inline constexpr std::uint16_t kCompactVersion = 3;
inline constexpr int kBlockSignals = 48;

struct CompactHeader {     // 48 bytes
  char magic[4];
  std::uint16_t version;
  std::uint16_t byte_order;
  std::uint32_t total_size;     // bytes of the whole file
  std::uint32_t checksum;       // CRC-32 of bytes [16, total_size)
  std::uint64_t skeleton_hash;  // as Header
  std::uint32_t frame_count;
  float sample_rate;
  std::uint16_t joint_count;
  std::uint8_t levels;
  std::uint8_t flags;           // kHasSkeleton, kHasFootCorrection, kHasAnnotations
  std::uint32_t table_size;     // bytes of the table stream (from byte 48)
  std::uint32_t skeleton_size;  // bytes of the skeleton section (the file's last bytes); 0 without
  std::uint32_t annotation_size;  // bytes of the annotation section (just before the skeleton section); 0 without
};
static_assert(sizeof(CompactHeader) == 48);

}  // namespace wavanim::wclip

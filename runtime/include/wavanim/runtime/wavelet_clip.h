// A baked wavelet clip (.wclip, docs/format.md#wclip) used in place from a
// caller-owned buffer. Load() validates everything the samplers rely on —
// sizes, offsets, table contents, value ranges, checksum — so that sampling
// a loaded clip cannot fail or read out of bounds. The clip is immutable and
// may be shared by any number of threads and characters.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "wavanim/runtime/clip_annotations.h"
#include "wavanim/runtime/coefficient_planes.h"
#include "wavanim/runtime/resident_payload.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

class WaveletClip {
 public:
  // Validates `bytes` (16-byte aligned; it must outlive the clip and not
  // change) and, on success, makes *out view it. Returns an empty string on
  // success, otherwise what is wrong and where (byte offset); *out is then
  // left empty.
  static std::string Load(std::span<const std::byte> bytes, WaveletClip* out);

  // Streaming a resident clip (docs/runtime.md#streaming): an engine reads
  // StreamingCoarseBytes (call it with the first bytes read, again until the
  // answer is no larger than what it has; 0: not a resident clip) into a
  // 16-byte aligned buffer of the whole file's size and calls LoadStreaming,
  // which validates that coarse part (its own checksum) and views the buffer:
  // the clip samples at once, its keys alone. Each streaming part
  // (StreamingPartRange: file bytes [first, second)) that arrives is copied to
  // its place and registered: RegisterStreamingPart validates it (checksum,
  // widths, sizes, value bounds) and from then on samplers use its blocks'
  // residuals. Parts arrive in any order, while other threads sample; a part
  // is written before it is registered and never after. The skeleton section
  // is not covered (tools load whole files).
  static std::size_t StreamingCoarseBytes(std::span<const std::byte> first_bytes);
  static std::string LoadStreaming(std::span<const std::byte> buffer, WaveletClip* out);
  int streaming_part_count() const { return static_cast<int>(resident_layout_.part_count); }
  std::pair<std::size_t, std::size_t> StreamingPartRange(int part) const;  // {0, 0} for no such part
  std::string RegisterStreamingPart(int part) const;
  // Whether a resident clip's block b has its residuals (its part registered, or the clip loaded whole).
  bool BlockPresent(int block) const {
    return resident_layout_.blocks_per_part == 0 || (present_parts_.bits.load(std::memory_order_acquire) >> wclip::PartOfBlock(resident_layout_, static_cast<std::uint32_t>(block))) & 1;
  }

  bool empty() const { return header_ == nullptr; }
  const wclip::Header& header() const { return *header_; }
  // The header's fields and the tables' places, as the view keeps them: a
  // sample reads them from the view, not from the (possibly cold) clip, so
  // that it can compute the rows and tables it needs and fetch them all
  // before the header arrives (as ACL's decompression context caches its
  // clip's metadata).
  int frame_count() const { return hot_.frame_count; }
  float sample_rate() const { return hot_.sample_rate; }
  float duration() const { return frame_count() > 1 ? static_cast<float>(frame_count() - 1) / sample_rate() : 0.0f; }
  int levels() const { return hot_.levels; }
  int joint_count() const { return hot_.joint_count; }
  std::uint64_t skeleton_hash() const { return hot_.skeleton_hash; }
  std::uint64_t content_id() const { return hot_.content_id; }
  std::size_t size_bytes() const { return hot_.total_size; }
  float segment_gain(int s) const { return hot_.segment_gain[s]; }

  std::span<const wclip::JointEntry> joints() const { return {hot_.joints, hot_.joint_count}; }
  std::span<const wclip::SignalEntry> signals() const { return {hot_.signals, hot_.signal_count}; }
  // Animated signals (and foot corrections), in either form.
  std::size_t animated_count() const { return hot_.animated_count; }
  // The packed form's animated table (empty for a resident clip, whose
  // per-signal records are in its payload: resident_signals()).
  std::span<const wclip::AnimatedEntry> animated() const { return {hot_.animated, resident_ ? 0 : hot_.animated_count}; }
  const wclip::ResidentSignal* resident_signals() const { return reinterpret_cast<const wclip::ResidentSignal*>(payload() + resident_layout_.signal_offset); }
  // The value of one quantisation step of coefficient segment s of animated
  // signal a (the reference decoder's dequantisation).
  double CoefficientStep(int a, int s) const {
    return resident_ ? resident_signals()[a].scale : static_cast<double>(hot_.animated[a].step) * hot_.segment_gain[s];
  }
  std::span<const wclip::FootEntry> feet() const { return {hot_.feet, hot_.foot_count}; }
  std::span<const float> constants() const { return {hot_.constants, hot_.constant_count}; }
  const std::uint8_t* payload() const { return hot_.payload; }
  std::span<const std::byte> skeleton_section() const {
    return {reinterpret_cast<const std::byte*>(base_) + header_->skeleton_offset, header_->skeleton_size};
  }

  // Events, sync markers and the root-motion track (empty without them).
  const ClipAnnotations& annotations() const { return annotations_; }

  // Empty when the clip can play on `skeleton` (same layout hash and joint
  // count, every corrected foot has a parent and a grandparent), else why not.
  std::string CheckSkeleton(const Skeleton& skeleton) const;

  // The length of segment s (0 = approximation, 1..L = d_L..d_1).
  int SegmentLength(int s) const { return segment_begin_[s + 1] - segment_begin_[s]; }
  int SegmentBegin(int s) const { return segment_begin_[s]; }

  // The resident form (resident_payload.h): keys and residual blocks instead
  // of coefficient planes; 0 wavelet levels.
  bool resident() const { return resident_; }
  const wclip::ResidentLayout& resident_layout() const { return resident_layout_; }
  // Levels of detail a sampler can drop (SamplingJob::level_of_detail): the
  // wavelet levels of a packed clip; 1 for a resident clip (its keys alone).
  int detail_levels() const { return resident_ ? (resident_layout_.block_count > 0 ? 1 : 0) : hot_.levels; }

  // The payload's coefficient planes (coefficient_planes.h); empty for a resident clip.
  const wclip::PlaneLayout& planes() const { return planes_; }
  const wclip::Plane& plane(int segment, int lane_class) const { return planes_.plane[segment][lane_class]; }
  const std::uint16_t* lane_table() const { return reinterpret_cast<const std::uint16_t*>(payload()); }
  // Per animated signal: where the sampler keeps its value (coefficient_planes.h: value order).
  const std::uint16_t* value_positions() const { return reinterpret_cast<const std::uint16_t*>(payload() + position_offset_); }
  const float* lane_scales() const { return reinterpret_cast<const float*>(payload() + planes_.lane_scale_offset); }
  // Per value position: the signal's value before its lanes are added.
  const float* approximation_bases() const { return reinterpret_cast<const float*>(payload() + planes_.base_offset); }
  template <typename Lane>
  const Lane* PlaneData(const wclip::Plane& p) const { return reinterpret_cast<const Lane*>(payload() + p.offset); }
  // The quantised coefficients q[0..frame_count) of animated signal a,
  // segments in order (for tools and the reference decoder).
  void ReadQuantised(int a, std::int32_t* q) const {
    if (resident_) wclip::ReadResidentSignal(resident_layout_, payload(), frame_count(), a, q);
    else wclip::ReadSignalLanes(planes_, animated(), a, segment_begin_, payload(), q);
  }

  float ConstantValue(const wclip::SignalEntry& s) const { return constants()[s.index]; }

 private:
  template <typename T>
  const T* At(std::uint32_t offset) const { return reinterpret_cast<const T*>(base_ + offset); }

  // Copies the header's fields into hot_ (after the header is checked).
  void CacheHeader();
  static std::string Load(std::span<const std::byte> bytes, WaveletClip* out, bool streaming);

  const std::uint8_t* base_ = nullptr;
  const wclip::Header* header_ = nullptr;
  struct Hot {
    int frame_count = 0, levels = 0;
    float sample_rate = 0;
    std::size_t joint_count = 0, signal_count = 0, animated_count = 0, foot_count = 0, constant_count = 0;
    std::uint64_t skeleton_hash = 0, content_id = 0, total_size = 0;
    float segment_gain[wclip::kMaxSegments] = {};
    const wclip::JointEntry* joints = nullptr;
    const wclip::SignalEntry* signals = nullptr;
    const wclip::AnimatedEntry* animated = nullptr;
    const wclip::FootEntry* feet = nullptr;
    const float* constants = nullptr;
    const std::uint8_t* payload = nullptr;
  } hot_;
  int segment_begin_[wclip::kMaxSegments + 1] = {};
  wclip::PlaneLayout planes_;
  bool resident_ = false;
  ClipAnnotations annotations_;
  wclip::ResidentLayout resident_layout_;
  std::uint32_t position_offset_ = 0;  // of the value positions in the payload
  // Bit p: streaming part p is present. Copied with the view (a view is a
  // value), published with release when a part is registered.
  struct PartMask {
    std::atomic<std::uint64_t> bits{0};
    PartMask() = default;
    PartMask(const PartMask& o) : bits(o.bits.load(std::memory_order_acquire)) {}
    PartMask& operator=(const PartMask& o) {
      bits.store(o.bits.load(std::memory_order_acquire), std::memory_order_release);
      return *this;
    }
  };
  mutable PartMask present_parts_;
};

// The skeleton section of a clip baked with one (for tools: export, inspect),
// and the length unit of the source file (metres per unit) when wanted.
// Allocates; not for the per-frame path. Returns an empty string on success.
std::string ReadEmbeddedSkeleton(const WaveletClip& clip, Skeleton* out, double* source_unit_in_metres = nullptr);
// The same from the bytes of a skeleton section (docs/format.md#skeleton;
// written by bake's WriteSkeletonSection), wherever it is stored: every count
// and value is checked and the skeleton Finalize()d.
std::string ReadSkeletonSection(std::span<const std::byte> section, Skeleton* out, double* source_unit_in_metres = nullptr);

// Owns a 16-byte aligned copy of a .wclip file and its loaded view. A
// compact (range-coded) file is expanded (compact_clip.h) into the resident
// form when it has no wavelet levels, else into the packed form; packed and
// resident files are used as they are.
class WaveletClipFile {
 public:
  enum class Expansion {
    kResident,  // compact files with 0 levels become resident (the default)
    kPacked,    // compact files become packed (tools, benchmark baselines)
  };
  // Larger files are refused before any byte is read: a clip of a few minutes
  // is under a megabyte, and a path to a device or a runaway file must not
  // exhaust memory.
  static constexpr std::uint64_t kDefaultMaxFileBytes = std::uint64_t{256} << 20;
  // Reads and validates `path` (a regular file of at most `max_file_bytes`);
  // returns an empty string on success, else a message that starts with the path.
  std::string Open(const std::string& path, Expansion expansion = Expansion::kResident,
                   std::uint64_t max_file_bytes = kDefaultMaxFileBytes);
  std::string Assign(std::span<const std::byte> bytes, const std::string& name, Expansion expansion = Expansion::kResident);
  const WaveletClip& clip() const { return clip_; }

 private:
  struct alignas(16) Block { std::byte bytes[16]; };
  std::vector<Block> storage_;
  WaveletClip clip_;
};

}  // namespace wavanim

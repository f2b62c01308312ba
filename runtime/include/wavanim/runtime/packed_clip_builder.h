// Writes the packed form of a .wclip (docs/format.md#wclip): header, tables,
// coefficient planes, skeleton section, content id and checksum. One writer
// for the two producers of packed clips — the baker (`--coding packed`) and
// the expansion of a compact, range-coded file on load (compact_clip.h) — so
// that both give the same bytes for the same contents.
//
// Use: fill PackedClipTables, LayOutPackedClip, allocate header.total_size
// zeroed bytes (16-byte aligned), WritePackedClipTables, then WriteSignalLanes
// (coefficient_planes.h) for every animated signal, then SealPackedClip.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wavanim/runtime/coefficient_planes.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim::wclip {

// Everything a packed clip holds but its coefficients.
struct PackedClipTables {
  std::uint64_t skeleton_hash = 0;
  std::uint32_t frame_count = 0;
  float sample_rate = 0.0f;
  int levels = 0;
  float segment_gain[kMaxSegments] = {1, 1, 1, 1, 1, 1, 1, 1};
  std::vector<JointEntry> joints;
  std::vector<SignalEntry> signals;
  std::vector<float> constants;
  std::vector<AnimatedEntry> animated;  // step, bias and widths; stream fields 0
  std::vector<FootEntry> feet;
  std::span<const std::byte> annotation_section;  // empty: none (clip_annotations.h)
  std::span<const std::byte> skeleton_section;    // empty: no skeleton section
};

struct PackedClipLayout {
  Header header{};  // every offset and size filled in; content id and checksum 0
  PlaneLayout planes;
  int segment_begin[kMaxSegments + 1] = {};  // as WaveletClip::SegmentBegin
  std::uint8_t* payload(std::uint8_t* file) const { return file + header.payload_offset; }
};

// Lays out the file. Returns an empty string on success, else which size
// exceeds the format's limits (counts beyond 16 bits, sections beyond 32 bits).
std::string LayOutPackedClip(const PackedClipTables& tables, PackedClipLayout* layout);

// Writes the header, the tables, the payload's lane tables and the skeleton
// section into `file` (layout.header.total_size zeroed bytes).
void WritePackedClipTables(const PackedClipTables& tables, const PackedClipLayout& layout, std::uint8_t* file);

// Once every byte is written: the content id (FNV-1a 64 of bytes [32, size))
// and the CRC-32 of bytes [16, size).
void SealPackedClip(std::uint8_t* file);

}  // namespace wavanim::wclip

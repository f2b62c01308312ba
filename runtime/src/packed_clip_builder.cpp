#include "wavanim/runtime/packed_clip_builder.h"

#include <cstring>

#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/fnv1a.h"

namespace wavanim::wclip {

std::string LayOutPackedClip(const PackedClipTables& t, PackedClipLayout* out) {
  *out = PackedClipLayout();
  if (t.joints.size() > 0xFFFF || t.signals.size() > 0xFFFF || t.animated.size() > 0xFFFF)
    return "more than 65535 joints, signals or animated signals";
  if (t.levels < 0 || t.levels >= kMaxSegments) return "level count out of range";
  SegmentBegins(static_cast<int>(t.frame_count), t.levels, out->segment_begin);
  out->planes = ComputePlaneLayout(t.animated, t.levels, out->segment_begin);
  if (out->planes.payload_size > 0x1FFFFFFFull) return "clip payload exceeds 512 MiB";

  Header& h = out->header;
  std::memcpy(h.magic, kMagic, 4);
  h.version = kVersion;
  h.byte_order = kByteOrderMark;
  h.skeleton_hash = t.skeleton_hash;
  h.frame_count = t.frame_count;
  h.sample_rate = t.sample_rate;
  h.joint_count = static_cast<std::uint16_t>(t.joints.size());
  h.signal_count = static_cast<std::uint16_t>(t.signals.size());
  h.animated_count = static_cast<std::uint16_t>(t.animated.size());
  h.levels = static_cast<std::uint8_t>(t.levels);
  h.flags = static_cast<std::uint8_t>((t.skeleton_section.empty() ? 0 : kHasSkeleton) | (t.feet.empty() ? 0 : kHasFootCorrection) |
                                      (t.annotation_section.empty() ? 0 : kHasAnnotations));
  std::uint64_t at = sizeof(Header);
  auto section = [&at](std::uint64_t bytes, std::uint32_t* offset) {
    *offset = bytes == 0 ? 0 : static_cast<std::uint32_t>(at);
    at = AlignSection(at + bytes);
  };
  section(sizeof(JointEntry) * t.joints.size(), &h.joint_table_offset);
  section(sizeof(SignalEntry) * t.signals.size(), &h.signal_table_offset);
  section(sizeof(AnimatedEntry) * t.animated.size(), &h.animated_table_offset);
  h.constant_count = static_cast<std::uint32_t>(t.constants.size());
  section(sizeof(float) * t.constants.size(), &h.constant_table_offset);
  h.foot_count = static_cast<std::uint32_t>(t.feet.size());
  section(sizeof(FootEntry) * t.feet.size(), &h.foot_table_offset);
  // Before the payload, so that a streamed clip has it with its coarse bytes.
  if (t.annotation_section.size() > 0xFFFFFFFFull) return "the annotation section would exceed 4 GiB";
  section(t.annotation_section.size(), &h.annotation_offset);
  h.payload_offset = static_cast<std::uint32_t>(at);
  h.payload_size = static_cast<std::uint32_t>(out->planes.payload_size);
  at = AlignSection(at + h.payload_size);
  if (!t.skeleton_section.empty()) {
    h.skeleton_size = static_cast<std::uint32_t>(t.skeleton_section.size());
    section(t.skeleton_section.size(), &h.skeleton_offset);
  }
  if (t.skeleton_section.size() > 0xFFFFFFFFull || at > 0xFFFFFFF0ull) return "the clip would exceed 4 GiB";
  h.total_size = static_cast<std::uint32_t>(at);
  for (int s = 0; s < kMaxSegments; ++s) h.segment_gain[s] = t.segment_gain[s];
  return {};
}

void WritePackedClipTables(const PackedClipTables& t, const PackedClipLayout& layout, std::uint8_t* file) {
  const Header& h = layout.header;
  auto put = [file](std::uint32_t offset, const void* data, std::size_t size) {
    if (size) std::memcpy(file + offset, data, size);
  };
  put(0, &h, sizeof h);
  put(h.joint_table_offset, t.joints.data(), sizeof(JointEntry) * t.joints.size());
  put(h.signal_table_offset, t.signals.data(), sizeof(SignalEntry) * t.signals.size());
  put(h.animated_table_offset, t.animated.data(), sizeof(AnimatedEntry) * t.animated.size());
  put(h.constant_table_offset, t.constants.data(), sizeof(float) * t.constants.size());
  put(h.foot_table_offset, t.feet.data(), sizeof(FootEntry) * t.feet.size());
  put(h.annotation_offset, t.annotation_section.data(), t.annotation_section.size());
  WriteLaneTables(layout.planes, t.animated, h.segment_gain, layout.payload(file));
  put(h.skeleton_offset, t.skeleton_section.data(), t.skeleton_section.size());
}

void SealPackedClip(std::uint8_t* file) {
  Header h;
  std::memcpy(&h, file, sizeof h);
  h.content_id = Fnv1a64(file + 32, h.total_size - 32);
  h.checksum = 0;
  std::memcpy(file, &h, sizeof h);
  h.checksum = Crc32(file + 16, h.total_size - 16);
  std::memcpy(file, &h, sizeof h);
}

}  // namespace wavanim::wclip

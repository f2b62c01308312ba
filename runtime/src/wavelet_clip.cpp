#include "wavanim/runtime/wavelet_clip.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "wavanim/runtime/clip_annotations.h"
#include "wavanim/runtime/compact_clip.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/resident_clip_builder.h"
#include "wavanim/runtime/wavelet.h"
#include "wavanim/runtime/wavelet_synthesis.h"

namespace wavanim {

namespace {

using namespace wclip;

std::uint64_t AllParts(const ResidentLayout& l) { return l.part_count >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << l.part_count) - 1; }

std::string Where(std::size_t offset, const std::string& what) { return "byte " + std::to_string(offset) + ": " + what; }

// A table [offset, offset + count * entry) must be aligned and inside the file.
std::string CheckTable(const Header& h, std::uint32_t offset, std::uint64_t count, std::size_t entry, const char* name) {
  if (count == 0) return {};
  if (offset % kAlignment) return Where(offset, std::string(name) + " offset is not " + std::to_string(kAlignment) + "-byte aligned");
  if (offset < sizeof(Header) || offset > h.total_size || count * entry > h.total_size - offset)
    return Where(offsetof(Header, joint_table_offset), std::string(name) + " [" + std::to_string(offset) + ", +" +
                                                        std::to_string(count * entry) + ") lies outside the " +
                                                        std::to_string(h.total_size) + "-byte file");
  return {};
}

bool IsRotationVector(SignalKind k) { return k >= SignalKind::kRotationVectorX && k <= SignalKind::kRotationVectorZ; }
bool IsEulerKind(SignalKind k) { return k >= SignalKind::kEulerX && k <= SignalKind::kEulerZ; }

// Largest |value| a decoded signal may take (metres, radians): far beyond any
// real clip, small enough that every sum the samplers form stays finite.
constexpr double kMaxMagnitude = 1.0e6;

}  // namespace

void WaveletClip::CacheHeader() {
  const Header& h = *header_;
  hot_.frame_count = static_cast<int>(h.frame_count);
  hot_.levels = h.levels;
  hot_.sample_rate = h.sample_rate;
  hot_.joint_count = h.joint_count, hot_.signal_count = h.signal_count, hot_.animated_count = h.animated_count;
  hot_.foot_count = h.foot_count, hot_.constant_count = h.constant_count;
  hot_.skeleton_hash = h.skeleton_hash, hot_.content_id = h.content_id, hot_.total_size = h.total_size;
  std::memcpy(hot_.segment_gain, h.segment_gain, sizeof hot_.segment_gain);
  hot_.joints = At<JointEntry>(h.joint_table_offset);
  hot_.signals = At<SignalEntry>(h.signal_table_offset);
  hot_.animated = At<AnimatedEntry>(h.animated_table_offset);
  hot_.feet = At<FootEntry>(h.foot_table_offset);
  hot_.constants = At<float>(h.constant_table_offset);
  hot_.payload = base_ + h.payload_offset;
}

std::string WaveletClip::Load(std::span<const std::byte> bytes, WaveletClip* out) { return Load(bytes, out, false); }

std::string WaveletClip::LoadStreaming(std::span<const std::byte> buffer, WaveletClip* out) { return Load(buffer, out, true); }

std::size_t WaveletClip::StreamingCoarseBytes(std::span<const std::byte> first) {
  if (first.size() < sizeof(Header)) return sizeof(Header);
  Header h;
  std::memcpy(&h, first.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, 4) != 0 || (h.flags & kResident) == 0 || h.payload_offset < sizeof(Header) || h.payload_offset > h.total_size ||
      h.total_size - h.payload_offset < sizeof(ResidentHeader))
    return 0;
  if (first.size() < std::size_t{h.payload_offset} + sizeof(ResidentHeader)) return std::size_t{h.payload_offset} + sizeof(ResidentHeader);
  ResidentHeader r;
  std::memcpy(&r, first.data() + h.payload_offset, sizeof r);
  ResidentLayout l;
  if (h.frame_count < 1 || h.frame_count > (1u << 24) || r.block_frames != static_cast<std::uint32_t>(kResidentBlockFrames) ||
      !ComputeResidentLayout(static_cast<int>(h.frame_count), h.animated_count, r.key_row_bits, r.blocks_per_part, &l))
    return 0;
  const std::uint64_t coarse = std::uint64_t{h.payload_offset} + l.blocks_offset;
  return coarse <= h.total_size ? static_cast<std::size_t>(coarse) : 0;
}

std::pair<std::size_t, std::size_t> WaveletClip::StreamingPartRange(int part) const {
  if (!resident_ || part < 0 || static_cast<std::uint32_t>(part) >= resident_layout_.part_count) return {0, 0};
  const auto* table = reinterpret_cast<const std::uint32_t*>(payload() + resident_layout_.block_table_offset);
  const std::size_t at = header_->payload_offset;
  const auto p = static_cast<std::uint32_t>(part);
  const std::size_t end = p + 1 == resident_layout_.part_count ? header_->payload_size : table[PartFirstBlock(resident_layout_, p + 1)];
  return {at + table[PartFirstBlock(resident_layout_, p)], at + end};
}

std::string WaveletClip::RegisterStreamingPart(int part) const {
  if (!resident_ || part < 0 || static_cast<std::uint32_t>(part) >= resident_layout_.part_count) return "no streaming part " + std::to_string(part);
  const auto p = static_cast<std::uint32_t>(part);
  std::uint32_t stored;
  std::memcpy(&stored, payload() + resident_layout_.part_table_offset + 4 * p, 4);
  if (ResidentPartCrc(payload(), header_->payload_size, resident_layout_, p) != stored) return "part " + std::to_string(part) + ": checksum mismatch (it is corrupt or not all there)";
  if (std::string e = CheckResidentPart(payload(), header_->payload_size, frame_count(), resident_layout_, p, kMaxMagnitude); !e.empty())
    return "part " + std::to_string(part) + ": " + Where(header_->payload_offset, e);
  present_parts_.bits.fetch_or(std::uint64_t{1} << p, std::memory_order_release);
  return {};
}

std::string WaveletClip::Load(std::span<const std::byte> bytes, WaveletClip* out, bool streaming) {
  *out = WaveletClip();
  const auto* base = reinterpret_cast<const std::uint8_t*>(bytes.data());
  if (IsCompactClip(bytes)) return Where(0, "a compact (range-coded) .wclip: expand it first (WaveletClipFile, or CompactClipReader)");
  if (reinterpret_cast<std::uintptr_t>(base) % kAlignment) return "the buffer is not 16-byte aligned";
  if (bytes.size() < sizeof(Header)) return "file of " + std::to_string(bytes.size()) + " bytes is shorter than the 128-byte header";
  const Header& h = *reinterpret_cast<const Header*>(base);
  if (std::memcmp(h.magic, kMagic, 4) != 0) return Where(0, "not a .wclip file (magic is not 'WCLP')");
  if (h.byte_order != kByteOrderMark) return Where(6, "byte-order mark is not FF FE (big-endian or corrupt)");
  if (h.version != kVersion) return Where(4, "format version " + std::to_string(h.version) + ", this runtime reads " + std::to_string(kVersion));
  if (h.total_size != bytes.size())
    return Where(8, "header says " + std::to_string(h.total_size) + " bytes, the buffer holds " + std::to_string(bytes.size()) + " (truncated or padded)");
  if (streaming && (h.flags & kResident) == 0) return Where(47, "only resident clips stream");
  if (!streaming && Crc32(base + 16, h.total_size - 16) != h.checksum) return Where(12, "checksum mismatch (file is corrupt)");
  if (h.frame_count < 1 || h.frame_count > (1u << 24)) return Where(32, "frame count " + std::to_string(h.frame_count) + " is not in [1, 2^24]");
  if (!std::isfinite(h.sample_rate) || h.sample_rate <= 0.0f || h.sample_rate > 1.0e5f) return Where(36, "sample rate is not a positive finite number");
  if (h.joint_count < 1) return Where(40, "no joints");
  const int n = static_cast<int>(h.frame_count);
  const int max_levels = std::min(wavelet::LevelCount(n), kMaxSegments - 1);
  if (h.levels > max_levels) return Where(46, "level count " + std::to_string(h.levels) + " exceeds " + std::to_string(max_levels) + " for " + std::to_string(n) + " frames");
  for (int s = 0; s < kMaxSegments; ++s) {
    const float g = h.segment_gain[s];
    if (!std::isfinite(g) || g <= 0.0f || g > 1.0e6f) return Where(offsetof(Header, segment_gain) + 4 * s, "segment gain is not a positive finite number");
  }
  if (std::string e = CheckTable(h, h.joint_table_offset, h.joint_count, sizeof(JointEntry), "joint table"); !e.empty()) return e;
  if (std::string e = CheckTable(h, h.signal_table_offset, h.signal_count, sizeof(SignalEntry), "signal table"); !e.empty()) return e;
  if (h.flags & kResident) {
    if (h.animated_table_offset != 0) return Where(offsetof(Header, animated_table_offset), "a resident clip has no animated table (its payload holds the signals)");
  } else if (std::string e = CheckTable(h, h.animated_table_offset, h.animated_count, sizeof(AnimatedEntry), "animated table"); !e.empty()) {
    return e;
  }
  if (std::string e = CheckTable(h, h.constant_table_offset, h.constant_count, sizeof(float), "constant table"); !e.empty()) return e;
  if (std::string e = CheckTable(h, h.foot_table_offset, h.foot_count, sizeof(FootEntry), "foot table"); !e.empty()) return e;
  if (std::string e = CheckTable(h, h.payload_offset, h.payload_size, 1, "payload"); !e.empty()) return e;
  if (h.payload_size < kPayloadPadding) return Where(offsetof(Header, payload_size), "payload is shorter than its 8 bytes of padding");
  if ((h.flags & kHasSkeleton) != 0) {
    if (std::string e = CheckTable(h, h.skeleton_offset, h.skeleton_size, 1, "skeleton section"); !e.empty()) return e;
  } else if (h.skeleton_offset != 0 || h.skeleton_size != 0) {
    return Where(offsetof(Header, skeleton_offset), "skeleton section given without the skeleton flag");
  }
  std::uint32_t annotation_size = 0;
  if ((h.flags & kHasAnnotations) != 0) {
    if (h.annotation_offset < sizeof(Header) || h.annotation_offset > h.total_size - sizeof(AnnotationHeader))
      return Where(offsetof(Header, annotation_offset), "annotation section offset " + std::to_string(h.annotation_offset) + " lies outside the file");
    std::memcpy(&annotation_size, base + h.annotation_offset, sizeof annotation_size);
    if (std::string e = CheckTable(h, h.annotation_offset, annotation_size, 1, "annotation section"); !e.empty()) return e;
  } else if (h.annotation_offset != 0) {
    return Where(offsetof(Header, annotation_offset), "annotation section given without the annotation flag");
  }
  if (((h.flags & kHasFootCorrection) != 0) != (h.foot_count != 0)) return Where(47, "foot-correction flag disagrees with the foot count");
  if (h.flags & ~(kHasSkeleton | kHasFootCorrection | kResident | kHasAnnotations)) return Where(47, "unknown flags");
  if ((h.flags & kResident) && h.levels != 0) return Where(46, "a resident clip has no wavelet levels");

  WaveletClip clip;
  clip.base_ = base;
  clip.header_ = &h;
  clip.CacheHeader();
  clip.resident_ = (h.flags & kResident) != 0;
  const int L = h.levels;
  SegmentBegins(n, L, clip.segment_begin_);

  // Joint table: contiguous signal ranges covering the signal table in order.
  std::uint32_t next_signal = 0;
  for (int j = 0; j < h.joint_count; ++j) {
    const JointEntry& e = clip.joints()[j];
    const std::size_t where = h.joint_table_offset + sizeof(JointEntry) * j;
    if (e.first_signal != next_signal || e.first_signal + e.signal_count > h.signal_count)
      return Where(where, "joint " + std::to_string(j) + ": signal range does not continue the previous joint's");
    next_signal += e.signal_count;
    if (e.rotation_source > static_cast<std::uint8_t>(RotationSource::kRotationVector))
      return Where(where + 3, "joint " + std::to_string(j) + ": unknown rotation source " + std::to_string(e.rotation_source));
    int seen = 0, rotation_vector = 0, euler = 0;
    for (int k = e.first_signal; k < e.first_signal + e.signal_count; ++k) {
      const SignalEntry& s = clip.signals()[k];
      const std::size_t sw = h.signal_table_offset + sizeof(SignalEntry) * k;
      if (s.kind >= kSignalKindCount) return Where(sw, "signal " + std::to_string(k) + ": unknown kind " + std::to_string(s.kind));
      if (seen & (1 << s.kind)) return Where(sw, "signal " + std::to_string(k) + ": joint " + std::to_string(j) + " has this kind twice");
      seen |= 1 << s.kind;
      const auto kind = static_cast<SignalKind>(s.kind);
      rotation_vector += IsRotationVector(kind);
      euler += IsEulerKind(kind);
      if (s.flags & ~kAnimated) return Where(sw + 1, "signal " + std::to_string(k) + ": unknown flags");
      if (s.flags & kAnimated) {
        if (s.index >= h.animated_count) return Where(sw + 2, "signal " + std::to_string(k) + ": animated index out of range");
      } else if (s.index >= h.constant_count) {
        return Where(sw + 2, "signal " + std::to_string(k) + ": constant index out of range");
      }
    }
    const auto source = static_cast<RotationSource>(e.rotation_source);
    if ((source == RotationSource::kRotationVector) != (rotation_vector > 0) || (rotation_vector != 0 && rotation_vector != 3))
      return Where(where + 3, "joint " + std::to_string(j) + ": rotation-vector signals must be exactly x, y, z with that rotation source");
    if (euler > 0 && source != RotationSource::kEuler)
      return Where(where + 3, "joint " + std::to_string(j) + ": Euler signals without the Euler rotation source");
  }
  if (next_signal != h.signal_count) return Where(h.joint_table_offset, "joint table covers " + std::to_string(next_signal) + " of " + std::to_string(h.signal_count) + " signals");

  for (std::uint32_t c = 0; c < h.constant_count; ++c) {
    const float v = clip.constants()[c];
    if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude) return Where(h.constant_table_offset + 4 * c, "constant " + std::to_string(c) + " is not a finite value in range");
  }

  // Animated entries: steps, widths, value range, streams inside the payload.
  for (int a = 0; a < (clip.resident() ? 0 : h.animated_count); ++a) {
    const AnimatedEntry& e = clip.animated()[a];
    const std::size_t where = h.animated_table_offset + sizeof(AnimatedEntry) * a;
    if (!std::isfinite(e.step) || e.step <= 0.0f) return Where(where, "animated signal " + std::to_string(a) + ": step is not positive and finite");
    double largest = 0.0;
    for (int s = 0; s < kMaxSegments; ++s) {
      if (e.width[s] > kMaxWidth) return Where(where + 16 + s, "animated signal " + std::to_string(a) + ": width " + std::to_string(e.width[s]) + " exceeds " + std::to_string(kMaxWidth));
      if (s > L && e.width[s] != 0) return Where(where + 16 + s, "animated signal " + std::to_string(a) + ": width given for a segment beyond the level count");
      if (s > L) continue;
      const double q = s == 0 ? std::max(std::abs(double(e.approximation_bias)), std::abs(double(e.approximation_bias) + std::ldexp(1.0, e.width[s]) - 1.0))
                              : std::ldexp(1.0, e.width[s]);
      largest += q * e.step * h.segment_gain[s] * clip.SegmentLength(s);
    }
    // A generous bound on any reconstructed value: every coefficient at its
    // largest, weights below 4 in magnitude.
    if (!(largest * 4.0 <= kMaxMagnitude * n)) return Where(where, "animated signal " + std::to_string(a) + ": coefficient range exceeds the decodable magnitude");
    if (e.reserved[0] != 0 || e.reserved[1] != 0) return Where(where + 8, "animated signal " + std::to_string(a) + ": reserved fields are not 0");
  }
  if (h.flags & kResident) {
    if (std::string e = CheckResidentCoarse(clip.payload(), h.payload_size, n, h.animated_count, &clip.resident_layout_); !e.empty())
      return Where(h.payload_offset, e);
    if (streaming) {
      std::uint32_t stored;
      std::memcpy(&stored, clip.payload() + offsetof(ResidentHeader, coarse_crc), 4);
      if (ResidentCoarseCrc(base, h.payload_offset, clip.resident_layout_) != stored)
        return Where(h.payload_offset + offsetof(ResidentHeader, coarse_crc), "checksum of the coarse part mismatch (it is corrupt)");
    } else {
      for (std::uint32_t p = 0; p < clip.resident_layout_.part_count; ++p)
        if (std::string e = CheckResidentPart(clip.payload(), h.payload_size, n, clip.resident_layout_, p, kMaxMagnitude); !e.empty())
          return Where(h.payload_offset, e);
      clip.present_parts_.bits.store(AllParts(clip.resident_layout_), std::memory_order_relaxed);
    }
    clip.position_offset_ = clip.resident_layout_.position_offset;
  } else {
    clip.planes_ = ComputePlaneLayout(clip.animated(), L, clip.segment_begin_);
    if (clip.planes_.payload_size != h.payload_size)
      return Where(offsetof(Header, payload_size), "payload of " + std::to_string(h.payload_size) + " bytes, its coefficient planes need " +
                                                        std::to_string(clip.planes_.payload_size));
    if (std::string e = CheckPlanes(clip.planes_, clip.animated(), clip.segment_begin_, h.segment_gain, clip.payload()); !e.empty())
      return Where(h.payload_offset, e);
    clip.position_offset_ = clip.planes_.position_offset;
  }
  for (std::uint32_t f = 0; f < h.foot_count; ++f) {
    const FootEntry& e = clip.feet()[f];
    const std::size_t where = h.foot_table_offset + sizeof(FootEntry) * f;
    if (e.joint >= h.joint_count) return Where(where, "foot " + std::to_string(f) + ": joint out of range");
    if (e.first_animated > h.animated_count || h.animated_count - e.first_animated < 3)
      return Where(where + 4, "foot " + std::to_string(f) + ": correction signals out of range");
  }
  if ((h.flags & kHasAnnotations) != 0) {
    const std::span<const std::byte> section(reinterpret_cast<const std::byte*>(base) + h.annotation_offset, annotation_size);
    if (std::string e = ClipAnnotations::Parse(section, n, h.sample_rate, &clip.annotations_); !e.empty()) return Where(h.annotation_offset, e);
  }
  wavelet::PrepareSynthesisTables();
  *out = std::move(clip);
  return {};
}

std::string WaveletClip::CheckSkeleton(const Skeleton& skeleton) const {
  if (skeleton.joint_count() != joint_count())
    return "clip has " + std::to_string(joint_count()) + " joints, skeleton " + std::to_string(skeleton.joint_count());
  if (skeleton.LayoutHash() != skeleton_hash()) return "clip was baked for another skeleton (layout hash differs)";
  for (const wclip::FootEntry& foot : feet()) {
    const int knee = skeleton.joints[foot.joint].parent;
    if (knee < 0 || skeleton.joints[knee].parent < 0)
      return "corrected foot " + skeleton.joints[foot.joint].name + " has no knee and hip above it";
  }
  return {};
}

namespace {

// Bounds-checked little-endian reads of the skeleton section.
class SectionReader {
 public:
  explicit SectionReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <typename T>
  T Read() {
    T v{};
    if (!ok_ || bytes_.size() - pos_ < sizeof(T)) {
      ok_ = false;
      return v;
    }
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  float Finite() {
    const float v = Read<float>();
    if (!std::isfinite(v)) ok_ = false;
    return v;
  }
  std::string String(std::size_t n) {
    if (!ok_ || bytes_.size() - pos_ < n) {
      ok_ = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(bytes_.data()) + pos_, n);
    pos_ += n;
    return s;
  }
  glm::quat Quat() {
    const float x = Finite(), y = Finite(), z = Finite(), w = Finite();
    return glm::quat(w, x, y, z);
  }
  glm::vec3 Vec3() {
    const float x = Finite(), y = Finite(), z = Finite();
    return glm::vec3(x, y, z);
  }
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace

std::string ReadSkeletonSection(std::span<const std::byte> section, Skeleton* out, double* source_unit_in_metres) {
  SectionReader r(section);
  const std::uint32_t joints = r.Read<std::uint32_t>(), end_sites = r.Read<std::uint32_t>(), channels = r.Read<std::uint32_t>();
  r.Read<std::uint32_t>();
  const double unit = r.Read<double>();
  if (r.ok() && !(unit > 0.0 && std::isfinite(unit))) return "skeleton section: source unit is not a positive number";
  const std::size_t size = section.size();
  // Each record takes at least a few bytes: a count beyond the section is corrupt.
  if (!r.ok() || joints > size / 4 || end_sites > size / 16 || channels > size / 14) return "skeleton section: counts exceed its size";
  Skeleton s;
  s.joints.resize(joints);
  for (Joint& j : s.joints) {
    j.name = r.String(r.Read<std::uint16_t>());
    j.parent = r.Read<std::int32_t>();
    j.rest.translation = r.Vec3();
    j.rest.rotation = r.Quat();
    j.rest.scale = r.Vec3();
    const std::uint8_t order = r.Read<std::uint8_t>();
    if (order > static_cast<std::uint8_t>(RotationOrder::ZYX)) return "skeleton section: joint " + j.name + " has an unknown rotation order";
    j.rotation_order = static_cast<RotationOrder>(order);
    if (r.Read<std::uint8_t>() != 0) {
      j.pre_rotation = r.Quat();
      j.post_rotation = r.Quat();
    }
  }
  s.end_sites.resize(end_sites);
  for (EndSite& e : s.end_sites) {
    e.parent = r.Read<std::int32_t>();
    e.offset = r.Vec3();
  }
  s.channels.resize(channels);
  for (Channel& c : s.channels) {
    c.joint = r.Read<std::int32_t>();
    const std::uint8_t type = r.Read<std::uint8_t>();
    if (type >= kChannelTypeCount) return "skeleton section: unknown channel type " + std::to_string(type);
    c.type = static_cast<ChannelType>(type);
    c.has_limits = r.Read<std::uint8_t>() != 0;
    c.lower = r.Finite();
    c.upper = r.Finite();
  }
  if (!r.ok()) return "skeleton section: truncated or holds a non-finite value (at section byte " + std::to_string(r.position()) + ")";
  for (const EndSite& e : s.end_sites)
    if (e.parent < 0 || e.parent >= static_cast<int>(joints)) return "skeleton section: end site parent out of range";
  if (std::string e = s.Finalize(); !e.empty()) return "skeleton section: " + e;
  *out = std::move(s);
  if (source_unit_in_metres) *source_unit_in_metres = unit;
  return {};
}

std::string ReadEmbeddedSkeleton(const WaveletClip& clip, Skeleton* out, double* source_unit_in_metres) {
  if (clip.empty() || (clip.header().flags & wclip::kHasSkeleton) == 0) return "the clip has no skeleton section";
  Skeleton s;
  if (std::string e = ReadSkeletonSection(clip.skeleton_section(), &s, source_unit_in_metres); !e.empty()) return e;
  if (s.LayoutHash() != clip.skeleton_hash()) return "skeleton section does not match the clip's skeleton hash";
  *out = std::move(s);
  return {};
}

std::string WaveletClipFile::Assign(std::span<const std::byte> bytes, const std::string& name, Expansion expansion) {
  clip_ = WaveletClip();
  storage_.clear();
  std::string error;
  if (IsCompactClip(bytes)) {
    CompactClipReader reader;
    error = reader.Parse(bytes);
    if (error.empty()) {
      storage_.resize((reader.expanded_size() + sizeof(Block) - 1) / sizeof(Block));
      error = reader.Expand({reinterpret_cast<std::byte*>(storage_.data()), reader.expanded_size()});
      if (error.empty()) error = WaveletClip::Load({reinterpret_cast<const std::byte*>(storage_.data()), reader.expanded_size()}, &clip_);
    }
    if (error.empty() && expansion == Expansion::kResident && clip_.levels() == 0) {
      ResidentClipBuilder builder;
      error = builder.Prepare(clip_);
      if (error.empty()) {
        std::vector<Block> resident((builder.size() + sizeof(Block) - 1) / sizeof(Block));
        builder.Write({reinterpret_cast<std::byte*>(resident.data()), builder.size()});
        storage_ = std::move(resident);
        error = WaveletClip::Load({reinterpret_cast<const std::byte*>(storage_.data()), builder.size()}, &clip_);
      }
    }
  } else {
    storage_.assign((bytes.size() + sizeof(Block) - 1) / sizeof(Block), Block{});
    if (!bytes.empty()) std::memcpy(storage_.data(), bytes.data(), bytes.size());
    error = WaveletClip::Load({reinterpret_cast<const std::byte*>(storage_.data()), bytes.size()}, &clip_);
  }
  if (!error.empty()) {
    storage_.clear();
    clip_ = WaveletClip();
    return name + ": " + error;
  }
  return {};
}

std::string WaveletClipFile::Open(const std::string& path, Expansion expansion, std::uint64_t max_file_bytes) {
  clip_ = WaveletClip();
  storage_.clear();
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return path + ": cannot open (no such file)";
  if (!std::filesystem::is_regular_file(status)) return path + ": not a regular file";
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return path + ": cannot read its size";
  if (size > max_file_bytes)
    return path + ": " + std::to_string(size) + " bytes exceeds the limit of " + std::to_string(max_file_bytes) + " bytes for a clip";
  std::ifstream in(path, std::ios::binary);
  if (!in) return path + ": cannot open";
  std::vector<char> bytes(static_cast<std::size_t>(size));
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) return path + ": read error (the file changed while being read?)";
  return Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, path, expansion);
}

}  // namespace wavanim

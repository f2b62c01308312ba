#include "wavanim/runtime/clip_annotations.h"

#include <cmath>
#include <cstring>

#include "wavanim/runtime/wavelet_clip.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

namespace wclip {

std::uint64_t RootMotionOffset(std::uint32_t event_count, std::uint32_t name_bytes) {
  return AlignSection(sizeof(AnnotationHeader) + std::uint64_t{sizeof(EventEntry)} * event_count + name_bytes);
}

std::uint64_t AnnotationSectionSize(std::uint32_t event_count, std::uint32_t name_bytes, std::uint32_t root_motion_size) {
  if (root_motion_size == 0) return sizeof(AnnotationHeader) + std::uint64_t{sizeof(EventEntry)} * event_count + name_bytes;
  return RootMotionOffset(event_count, name_bytes) + root_motion_size;
}

}  // namespace wclip

namespace {

std::string At(std::size_t offset, const std::string& what) { return "annotation byte " + std::to_string(offset) + ": " + what; }

}  // namespace

std::string ClipAnnotations::Parse(std::span<const std::byte> section, int frame_count, float sample_rate, ClipAnnotations* out) {
  using namespace wclip;
  *out = ClipAnnotations();
  if (reinterpret_cast<std::uintptr_t>(section.data()) % kAlignment) return "the annotation section is not 16-byte aligned";
  if (section.size() < sizeof(AnnotationHeader)) return At(0, "the section is shorter than its 16-byte header");
  AnnotationHeader h;
  std::memcpy(&h, section.data(), sizeof h);
  if (h.size != section.size()) return At(0, "size " + std::to_string(h.size) + " disagrees with the " + std::to_string(section.size()) + " bytes given");
  if (h.version != kAnnotationVersion) return At(4, "version " + std::to_string(h.version) + ", this runtime reads " + std::to_string(kAnnotationVersion));
  if (AnnotationSectionSize(h.event_count, h.name_bytes, h.root_motion_size) != h.size)
    return At(0, "size " + std::to_string(h.size) + " is not what " + std::to_string(h.event_count) + " events, " + std::to_string(h.name_bytes) +
                     " name bytes and a root-motion clip of " + std::to_string(h.root_motion_size) + " bytes take");
  const float duration = frame_count > 1 ? static_cast<float>(frame_count - 1) / sample_rate : 0.0f;
  const std::byte* events = section.data() + sizeof h;
  const char* names = reinterpret_cast<const char*>(events + std::size_t{sizeof(EventEntry)} * h.event_count);
  float previous = 0.0f;
  for (std::uint32_t i = 0; i < h.event_count; ++i) {
    const std::size_t where = sizeof h + std::size_t{sizeof(EventEntry)} * i;
    EventEntry e;
    std::memcpy(&e, events + sizeof(EventEntry) * i, sizeof e);
    const std::string which = "event " + std::to_string(i) + ": ";
    if (!std::isfinite(e.time) || e.time < 0.0f || e.time > duration)
      return At(where, which + "time is not in [0, " + std::to_string(duration) + "] s");
    if (e.time < previous) return At(where, which + "times must not decrease");
    previous = e.time;
    if (e.name_length < 1 || e.name_length > kMaxEventNameLength) return At(where + 8, which + "name length is not in [1, 255]");
    if (e.name_offset > h.name_bytes || e.name_length > h.name_bytes - e.name_offset) return At(where + 4, which + "name lies outside the name table");
    if (e.kind > static_cast<std::uint8_t>(ClipEventKind::kSyncMarker)) return At(where + 10, which + "unknown kind " + std::to_string(e.kind));
    if (e.reserved != 0) return At(where + 11, which + "reserved byte is not 0");
  }
  if (h.root_motion_size != 0) {
    const std::uint64_t offset = RootMotionOffset(h.event_count, h.name_bytes);
    const std::span<const std::byte> bytes = section.subspan(offset, h.root_motion_size);
    if (bytes.size() >= sizeof(Header)) {
      Header inner;
      std::memcpy(&inner, bytes.data(), sizeof inner);
      if (inner.flags & kHasAnnotations) return At(offset, "the root-motion clip has annotations of its own");
    }
    WaveletClip track;
    if (std::string e = WaveletClip::Load(bytes, &track); !e.empty()) return At(offset, "root-motion clip: " + e);
    if (track.joint_count() != 1) return At(offset, "the root-motion clip has " + std::to_string(track.joint_count()) + " joints, not 1");
    if (track.frame_count() != frame_count || track.sample_rate() != sample_rate)
      return At(offset, "the root-motion clip's frames or rate differ from the clip's");
    out->root_motion_ = bytes;
  }
  out->section_ = section;
  out->events_ = events;
  out->names_ = names;
  out->event_count_ = h.event_count;
  return {};
}

ClipEvent ClipAnnotations::event(int i) const {
  wclip::EventEntry e;
  std::memcpy(&e, events_ + sizeof(wclip::EventEntry) * static_cast<std::size_t>(i), sizeof e);
  return {e.time, std::string_view(names_ + e.name_offset, e.name_length), static_cast<ClipEventKind>(e.kind)};
}

int ClipAnnotations::LowerBound(float time) const {
  int lo = 0, hi = event_count();
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    float t;
    std::memcpy(&t, events_ + sizeof(wclip::EventEntry) * static_cast<std::size_t>(mid), sizeof t);
    if (t < time) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

}  // namespace wavanim

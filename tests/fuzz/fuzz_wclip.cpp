// libFuzzer: the .wclip reader (packed and resident forms), the compact-clip
// expander and the sampler behind them. The size field and checksum are fixed
// up over the mutated bytes first, so mutations reach the field validation; a
// clip that loads is then sampled (with its embedded skeleton) at every
// stored frame (the first 512), between frames and at odd times, at every
// level of detail, with and without its base pose; its events, sync markers
// and root-motion track are read. Every input is also
// offered to the streaming loader; a resident clip that loads whole is then
// streamed (its coarse and part checksums fixed up), every part registered,
// and must sample to the same bits.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "wavanim/runtime/clip_events.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/root_motion.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/wavelet_clip.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 16) {
    const std::uint32_t total = static_cast<std::uint32_t>(bytes.size());
    std::memcpy(bytes.data() + 8, &total, 4);
    const std::uint32_t crc = wavanim::Crc32(bytes.data() + 16, bytes.size() - 16);
    std::memcpy(bytes.data() + 12, &crc, 4);
  }
  struct alignas(16) Block { std::byte b[16]; };
  std::vector<Block> aligned((bytes.size() + 15) / 16);
  if (!bytes.empty()) std::memcpy(aligned.data(), bytes.data(), bytes.size());
  const std::span<const std::byte> view(reinterpret_cast<const std::byte*>(aligned.data()), bytes.size());
  {
    wavanim::WaveletClip streamed;
    if (wavanim::WaveletClip::LoadStreaming(view, &streamed).empty())
      for (int p = 0; p < streamed.streaming_part_count(); ++p) (void)streamed.RegisterStreamingPart(p);
  }
  wavanim::WaveletClipFile file;
  if (!file.Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, "fuzz.wclip").empty()) return 0;
  const wavanim::WaveletClip& clip = file.clip();
  wavanim::Skeleton skeleton;
  // The annotations of a clip that loads: every event readable, crossings and
  // sync positions at odd times, and the root-motion track's deltas finite.
  wavanim::ClipEvent crossed[4];
  for (const float t : {-1.0f, 0.0f, 0.37f, 1e6f}) {
    if (wavanim::EventsCrossed(clip, t, t + 2.5f, true, crossed) < 0 || wavanim::EventsCrossed(clip, t + 2.5f, t, false, crossed) < 0) __builtin_trap();
    const wavanim::SyncPosition p = wavanim::SyncPositionAt(clip, std::min(std::max(t, 0.0f), clip.duration()));
    if (!(p.fraction >= 0.0f && p.fraction <= 1.0f)) __builtin_trap();
  }
  for (int i = 0; i < clip.annotations().event_count(); ++i)
    if (clip.annotations().event(i).name.empty()) __builtin_trap();
  wavanim::RootMotionTrack track;
  if (track.Bind(clip).empty()) {
    wavanim::SamplingContext track_context(track.clip());
    wavanim::Transform delta;
    wavanim::RootMotionJob job{&track, -0.3f, 7.9f, true, &track_context, &delta};
    if (!job.Run()) __builtin_trap();
  }
  if (!wavanim::ReadEmbeddedSkeleton(clip, &skeleton).empty() || !clip.CheckSkeleton(skeleton).empty()) return 0;
  wavanim::SamplingContext context(clip);
  std::vector<wavanim::Transform> pose(skeleton.joint_count());
  wavanim::SamplingJob job;
  job.clip = &clip;
  job.skeleton = &skeleton;
  job.context = &context;
  job.output = pose;
  wavanim::ClipBasePose base;
  if (!base.Build(clip, skeleton).empty()) __builtin_trap();  // CheckSkeleton passed
  std::vector<float> times = {0.0f, 0.013f, 0.5f * clip.duration(), clip.duration(), -1.0f, 1e9f};
  for (int f = 0; f < std::min(clip.frame_count(), 512); ++f) {
    times.push_back(static_cast<float>(f) / clip.sample_rate());
    times.push_back((static_cast<float>(f) + 0.5f) / clip.sample_rate());
  }
  for (int lod = 0; lod <= clip.detail_levels(); ++lod) {
    job.level_of_detail = lod;
    for (std::size_t i = 0; i < times.size(); ++i) {
      job.time = times[i];
      job.base_pose = (i & 1) ? &base : nullptr;  // both paths, alternately
      if (!job.Run()) __builtin_trap();
    }
  }
  // (A compact input was expanded: only a resident input is the loaded clip byte for byte.)
  if (clip.resident() && clip.size_bytes() == bytes.size() && std::memcmp(&clip.header(), aligned.data(), bytes.size()) == 0) {
    // The same file streamed: fix its streaming checksums, load the coarse part, register every part.
    auto* raw = reinterpret_cast<std::uint8_t*>(aligned.data());
    const wavanim::wclip::ResidentLayout& l = clip.resident_layout();
    const std::uint32_t payload_offset = clip.header().payload_offset, payload_size = clip.header().payload_size;
    for (std::uint32_t p = 0; p < l.part_count; ++p) {
      const std::uint32_t crc = wavanim::wclip::ResidentPartCrc(raw + payload_offset, payload_size, l, p);
      std::memcpy(raw + payload_offset + l.part_table_offset + 4 * p, &crc, 4);
    }
    const std::uint32_t coarse = wavanim::wclip::ResidentCoarseCrc(raw, payload_offset, l);
    std::memcpy(raw + payload_offset + offsetof(wavanim::wclip::ResidentHeader, coarse_crc), &coarse, 4);
    wavanim::WaveletClip streamed;
    if (!wavanim::WaveletClip::LoadStreaming(view, &streamed).empty()) __builtin_trap();
    for (int p = 0; p < streamed.streaming_part_count(); ++p)
      if (!streamed.RegisterStreamingPart(p).empty()) __builtin_trap();
    wavanim::SamplingContext whole_context(clip), streamed_context(streamed);
    std::vector<wavanim::Transform> whole_pose(skeleton.joint_count()), streamed_pose(skeleton.joint_count());
    wavanim::SamplingJob a, b;
    a.clip = &clip, a.skeleton = &skeleton, a.context = &whole_context, a.output = whole_pose;
    b.clip = &streamed, b.skeleton = &skeleton, b.context = &streamed_context, b.output = streamed_pose;
    for (const float t : times) {
      a.time = b.time = t;
      if (!a.Run() || !b.Run()) __builtin_trap();
      if (std::memcmp(whole_pose.data(), streamed_pose.data(), whole_pose.size() * sizeof(wavanim::Transform)) != 0) __builtin_trap();
    }
  }
  return 0;
}

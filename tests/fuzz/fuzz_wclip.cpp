// libFuzzer: the .wclip reader (packed and resident forms), the compact-clip
// expander and the sampler behind them. The size field and checksum are fixed
// up over the mutated bytes first, so mutations reach the field validation; a
// clip that loads is then sampled (with its embedded skeleton) at every
// stored frame (the first 512), between frames and at odd times, at every
// level of detail, with and without its base pose.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "wavanim/runtime/crc32.h"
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
  wavanim::WaveletClipFile file;
  if (!file.Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, "fuzz.wclip").empty()) return 0;
  const wavanim::WaveletClip& clip = file.clip();
  wavanim::Skeleton skeleton;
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
    for (const float t : times) {
      job.time = t;
      job.base_pose = (static_cast<int>(t * 7.0f) & 1) ? &base : nullptr;
      if (!job.Run()) __builtin_trap();
    }
  }
  return 0;
}

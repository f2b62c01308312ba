// A .wclip sampled by the runtime as a game samples it (SamplingJob, then
// model space), for the tools that show or compare what a game would see:
// `wavanim sample`, the browser viewer (web/wasm), whose decode the tests
// compare with this one's native build.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "wavanim/runtime/clip_base_pose.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

class WclipSampler {
 public:
  WclipSampler() = default;
  WclipSampler(const WclipSampler&) = delete;  // the clip views this object's storage
  WclipSampler& operator=(const WclipSampler&) = delete;

  // Validates the asset and reads its embedded skeleton (or uses `skeleton`
  // when the asset was baked without one). Throws ImportError naming `name`.
  void Load(std::span<const std::byte> bytes, const std::string& name, const Skeleton* skeleton = nullptr);
  void LoadFile(const std::string& path, const Skeleton* skeleton = nullptr);

  const WaveletClip& clip() const { return file_.clip(); }
  const Skeleton& skeleton() const { return skeleton_; }

  // Local transforms at `time` (seconds; clamped, or wrapped with `loop`).
  void SampleLocal(float time, bool loop, int level_of_detail, std::span<Transform> out);
  // Model-space joint origins at `time`: x, y, z per joint (metres).
  void SamplePositions(float time, bool loop, int level_of_detail, std::span<float> xyz);

  // The cost of one SamplingJob::Run (the local pose; model space not
  // included), in ns: `calls` calls of forward playback at 60 Hz (looping)
  // and `calls` at random times (a fixed sequence). The same code measures
  // the native build (`wavanim sample --timing`) and the viewer's
  // WebAssembly build, so the two figures compare like with like.
  struct SamplingCost {
    double forward_ns = 0, random_ns = 0;
  };
  SamplingCost MeasureSamplingCost(int calls);

 private:
  WaveletClipFile file_;
  Skeleton skeleton_;
  ClipBasePose base_;
  SamplingContext context_;
  std::vector<Transform> local_, model_;
  float observed_ = 0.0f;  // MeasureSamplingCost's running sum of samples
};

}  // namespace wavanim

// Samples a wavelet clip at a time into local joint transforms
// (docs/runtime.md#sampling).
//
// Per animated signal the value at a stored frame f is  sum_k w_k(f) * c_k,
// the synthesis row of f (wavelet_synthesis.h, shared by every signal of the
// clip) against the signal's dequantised coefficients: O(levels) reads, no
// whole-signal decode. Between stored frames values are interpolated
// linearly (angles are unwrapped signals, so this never crosses a wrap), then
// converted to rotations per joint.
//
// Output is AoS (one Transform per joint): the skeletons are small (30-70
// joints), the blending and local-to-model jobs read a joint's whole transform
// at once, and it is what engines hand on to their own pose buffers.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

// Per-character, per-clip-slot cache: the decoded signal values at the two
// stored frames around the last sample time. Forward playback decodes each
// stored frame once; a step of one frame shifts the cache; any other jump, or
// a different clip (by content id, not address), starts afresh. Not shared
// between threads.
class SamplingContext {
 public:
  SamplingContext() = default;
  explicit SamplingContext(int max_signals) { Resize(max_signals); }
  // Allocates for clips of up to `max_signals` value slots (the only
  // allocation): a clip needs signals().size() + 3 * feet().size()
  // (RequiredSlots).
  void Resize(int max_signals);
  static int RequiredSlots(const WaveletClip& clip) { return static_cast<int>(clip.signals().size() + 3 * clip.feet().size()); }
  void Invalidate();
  int max_signals() const { return static_cast<int>(values_[0].size()); }
  std::size_t size_bytes() const;

 private:
  friend struct SamplingJob;
  std::uint64_t clip_id_ = 0;
  std::int64_t frame_ = -1;        // values_[0] holds frame_, values_[1] frame_ + 1 (clamped)
  std::vector<float> values_[2];   // per signal of the clip
  std::vector<std::uint64_t> decoded_[2];  // bit per signal: values_[i] is valid
};

struct SamplingJob {
  const WaveletClip* clip = nullptr;
  // The skeleton the clip was baked for (clip->CheckSkeleton(*skeleton) is
  // empty; check once when binding, not per frame): rest transforms, rotation
  // orders and pre/post rotations.
  const Skeleton* skeleton = nullptr;
  // Seconds. loop = false clamps to [0, duration]; loop = true wraps with
  // period duration = (frame_count - 1) / sample_rate, frame n-1 meeting frame 0.
  float time = 0.0f;
  bool loop = false;
  // Optional, one byte per joint: non-zero = sample this joint. Joints left
  // out cost nothing and their output entries are not written. A corrected
  // foot (foot IK) is corrected only when its whole chain up to the root is sampled.
  std::span<const std::uint8_t> joint_mask;
  SamplingContext* context = nullptr;
  std::span<Transform> output;  // >= joint count

  bool Validate() const;
  // Returns false (and does nothing) when Validate() fails.
  bool Run() const;
};

// Converts a clip time to the stored frame pair: frame f, weight of f + 1.
void ClipFrameAt(const WaveletClip& clip, float time, bool loop, int* frame, float* alpha);

}  // namespace wavanim

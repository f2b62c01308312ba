// Samples a wavelet clip at a time into local joint transforms
// (docs/runtime.md#sampling).
//
// A resident clip (the default, resident_payload.h) stores each value at a
// stored frame as its keys, the line between them and a fixed-width
// residual: a few reads per signal at any frame, or, during playback, a
// block decoded once into the context. A packed clip evaluates per signal
// sum_k w_k(f) * c_k, the synthesis row of f (wavelet_synthesis.h, shared by
// every signal of the clip), against its position-major coefficient planes
// (coefficient_planes.h): each term is one weight times a contiguous run of
// lanes, for all signals at once. Between stored frames values are
// interpolated linearly (angles are unwrapped signals, so this never crosses
// a wrap), then converted to rotations per joint.
//
// Output is AoS (one Transform per joint): the skeletons are small (30-70
// joints), the blending and local-to-model jobs read a joint's whole transform
// at once, and it is what engines hand on to their own pose buffers.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wavanim/runtime/clip_base_pose.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

// Per-character, per-clip-slot cache: the decoded signal values at the two
// stored frames around the last sample time, which coefficient lanes the
// last joint mask selects, and for a resident clip the block being played. Sampling again between the same two frames only
// interpolates; a step of one frame shifts the cache and decodes one frame; any
// other jump (a seek) decodes the interpolated value directly, in one pass
// with the two frames' weights blended, and caches no frame; the next sample
// near that seek decodes and caches the frame pair (playback resumed). A different clip (by content id, not
// address) or a different mask (by contents, compared byte for byte) starts
// afresh. Not shared
// between threads.
class SamplingContext {
 public:
  SamplingContext() = default;
  explicit SamplingContext(const WaveletClip& clip) { Reserve(clip); }
  // Grows the buffers to fit `clip` (the only allocation: call it when a clip
  // is bound to the slot, not per frame). A context fits every clip it was
  // reserved for.
  void Reserve(const WaveletClip& clip);
  bool Fits(const WaveletClip& clip) const;
  // Forgets the cached frames (the next sample decodes afresh); the lane
  // selection stays, keyed by clip and mask.
  void Invalidate();
  std::size_t size_bytes() const;

  struct Run {  // lanes [begin, end) of the planes of one lane size
    std::uint16_t begin, end;
  };

 private:
  friend struct SamplingJob;
  std::uint64_t clip_id_ = 0;
  bool have_selection_ = false;    // selected_ and runs_ are for mask_ (empty: every joint)
  bool mask_empty_ = true;
  std::vector<std::uint8_t> mask_;  // per joint, a copy of the mask they were built for
  int level_of_detail_ = 0;  // of the cached frames
  std::int64_t frame_ = -1;  // values_[0] holds frame_; values_[1] frame_ + 1 when have_next_
  std::int64_t seek_frame_ = -2;  // the pair of the last seek, decoded blended (not cached)
  bool have_next_ = false;
  std::vector<float> values_[2];        // per value position (WaveletClip::value_positions)
  std::vector<float> accumulator_[2];   // per lane of the lane size being decoded
  std::vector<std::uint8_t> selected_;  // per animated signal: its joint (or foot chain) is sampled
  std::vector<Run> runs_;               // the selected lanes of each lane size, one size after another
  std::uint32_t class_runs_[wclip::kLaneSizeCount][2] = {};  // [first, end) into runs_
  // A resident clip's cursor: the block last decoded whole (its keys and
  // residuals, resident_decode.h), for playback within it; -1 none. A block
  // is decoded whole when playback enters it from the one before or after
  // (or sampling stays in it); a seek elsewhere decodes its two frames alone.
  int block_ = -1, last_block_ = -2;
  bool block_keys_only_ = false;
  std::vector<std::int32_t> block_values_;  // base, delta (per signal), then the residuals (per interior frame and signal)
};

struct SamplingJob {
  const WaveletClip* clip = nullptr;
  // The skeleton the clip was baked for (clip->CheckSkeleton(*skeleton) is
  // empty; check once when binding, not per frame): rest transforms, rotation
  // orders and pre/post rotations.
  const Skeleton* skeleton = nullptr;
  // Optional, and what a game should pass: the clip's base pose on this
  // skeleton (ClipBasePose::Build, once per clip and skeleton, shared by every
  // character). With it only the joints with animated signals are converted;
  // the result is the same. It must fit the clip (Validate checks the content id).
  const ClipBasePose* base_pose = nullptr;
  // Seconds. loop = false clamps to [0, duration]; loop = true wraps with
  // period duration = (frame_count - 1) / sample_rate, frame n-1 meeting frame 0.
  float time = 0.0f;
  bool loop = false;
  // Optional, one byte per joint: non-zero = sample this joint. Joints left
  // out cost nothing (their coefficient lanes are skipped) and their output
  // entries are not written. A corrected
  // foot (foot IK) is corrected only when its whole chain up to the root is sampled.
  std::span<const std::uint8_t> joint_mask;
  // Levels of detail dropped (docs/runtime.md#level-of-detail): 0 samples
  // everything stored; each level more drops the finest remaining wavelet
  // level of a packed clip (its details read as 0); on a resident clip 1 or
  // more samples its keys alone (every 8th frame, interpolated). Clamped to
  // clip->detail_levels(). A character far from the camera reads and
  // computes less.
  int level_of_detail = 0;
  SamplingContext* context = nullptr;  // Reserve()d for the clip
  std::span<Transform> output;  // >= joint count

  bool Validate() const;
  // Returns false (and does nothing) when Validate() fails.
  bool Run() const;

 private:
  void SelectLanes() const;
  void PrefetchConversion() const;
  void DecodeFrames(int frame, int frames, int first, float blend = -1.0f) const;
  void DecodeResident(int frame, int frames, int first, float blend) const;
  int DroppedLevels() const;
};

// Converts a clip time to the stored frame pair: frame f, weight of f + 1.
void ClipFrameAt(const WaveletClip& clip, float time, bool loop, int* frame, float* alpha);

}  // namespace wavanim

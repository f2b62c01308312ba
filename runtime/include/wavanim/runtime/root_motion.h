// Root motion (docs/runtime.md#root-motion): how far the character moves and
// turns between two playback times, from the root-motion track that
// `wavanim bake --root-motion` stores beside the in-place clip. The game
// applies the delta to the character's world transform (world = world * delta)
// and samples the in-place clip for the pose, as Unreal and Unity do.
#pragma once

#include <span>
#include <string>

#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

// The track of one clip, bound once (it allocates: the track's one-joint
// skeleton); shared by every character that plays the clip. The clip's bytes
// must outlive it.
class RootMotionTrack {
 public:
  // Empty on success; else why (the clip has no root-motion track, or the
  // track's skeleton section is missing).
  std::string Bind(const WaveletClip& clip);
  bool bound() const { return !clip_.empty(); }
  const WaveletClip& clip() const { return clip_; }  // for SamplingContext::Reserve
  float duration() const { return clip_.duration(); }
  // The track's transform at `time`, clamped to [0, duration]: the root's
  // ground position and heading (planar) or its whole transform (full).
  Transform Sample(float time, SamplingContext* context) const;
  // The track at time 0, and the move of one whole cycle M(0)^-1 M(duration),
  // decoded once at Bind (every looping delta needs both).
  const Transform& start() const { return start_; }
  const Transform& cycle() const { return cycle_; }

 private:
  WaveletClip clip_;
  Skeleton skeleton_;
  Transform start_, cycle_;
};

// The root-motion delta over [from, to]: the rigid move from the track's
// transform at `from` to the one at `to`, expressed in the frame at `from`.
// Times are unwrapped playback seconds: with loop, each pass over the end
// adds the whole cycle's move (from > to plays backward, and gives the
// inverse); without, both are clamped to [0, duration]. Allocation-free.
struct RootMotionJob {
  const RootMotionTrack* track = nullptr;
  float from = 0.0f, to = 0.0f;
  bool loop = false;
  SamplingContext* context = nullptr;  // Reserve()d for track->clip()
  Transform* output = nullptr;

  bool Validate() const;
  bool Run() const;  // false (and nothing written) when Validate() fails
};

// Deltas of clips blended with `weights` (normalised here; the blend's
// weights): translations averaged, rotations by the weighted sum of
// quaternions in one hemisphere, normalised. Identity if every weight is 0.
Transform BlendRootMotion(std::span<const Transform> deltas, std::span<const float> weights);

// The inverse of a rigid transform (scale 1): Compose(InverseRigid(x), x) is the identity.
Transform InverseRigid(const Transform& x);

}  // namespace wavanim

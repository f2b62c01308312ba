// A bake with annotations (docs/runtime.md#root-motion, #events): the root
// motion split off and coded as its own one-joint clip, foot-down sync markers
// found from the foot contacts, and the source's events, all stored in the
// asset's annotation section beside the (in-place) clip.
#pragma once

#include <optional>
#include <vector>

#include "wavanim/bake/codec/clip_annotation_writer.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/root_motion.h"

namespace wavanim {

struct AnnotationOptions {
  std::optional<RootMotionMode> root_motion;  // none: the clip is baked as it moves
  bool foot_markers = false;                  // foot-down sync markers
  std::vector<int> marker_feet;               // empty: the feet detected by name (DetectFeet)
  std::vector<AnnotatedEvent> events;         // given events (from the source file)
};

struct AnnotatedBakeResult {
  BakeResult result;    // of the asset (its bytes hold the annotations)
  Clip baked;           // what the codec coded: the in-place clip with root motion, else the source
  std::size_t root_motion_bytes = 0;  // of the coded track (0 without)
  ErrorReport root_motion_error;      // the track's own error (its one joint and shell)
  int markers = 0, events = 0;
};

// Throws wavanim::Error as SplitRootMotion and WriteAnnotationSection do, and
// when foot markers are asked for on a skeleton with no foot.
AnnotatedBakeResult BakeAnnotatedClip(const Clip& clip, BakeSettings settings, const AnnotationOptions& options);

}  // namespace wavanim

// Foot-down sync markers (docs/runtime.md#events): where each foot lands,
// found from the foot contacts that the codec's foot correction measures, so
// that the clips of a locomotion blend can be played in step (clip_events.h).
#pragma once

#include <vector>

#include "wavanim/bake/codec/clip_annotation_writer.h"
#include "wavanim/bake/codec/foot_correction.h"

namespace wavanim {

// One sync marker at the first frame of each contact of each foot, named
// "foot_down_l" / "foot_down_r" by the side the joint's name says (else
// "foot_down_<joint>"). The clip is taken as a cycle: a contact that runs
// through its last frame into its first is one landing, not two. Contacts
// shorter than `min_frames` are flicker and give no marker.
std::vector<AnnotatedEvent> DetectFootDownMarkers(const Clip& clip, const std::vector<int>& feet, const FootContactOptions& options = {},
                                                  int min_frames = 3);

}  // namespace wavanim

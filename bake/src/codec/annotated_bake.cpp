#include "wavanim/bake/codec/annotated_bake.h"

#include <algorithm>
#include <cmath>

#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/foot_markers.h"
#include "wavanim/base/error.h"

namespace wavanim {

AnnotatedBakeResult BakeAnnotatedClip(const Clip& clip, BakeSettings settings, const AnnotationOptions& options) {
  AnnotatedBakeResult out;
  std::vector<AnnotatedEvent> events = options.events;
  out.events = static_cast<int>(events.size());
  if (options.foot_markers) {
    const std::vector<int> feet = options.marker_feet.empty() ? DetectFeet(*clip.skeleton) : options.marker_feet;
    if (feet.empty()) throw Error("foot markers: no joint is named like a foot");
    // On the source: a planted foot is still in world space, not in the in-place clip's moving frame.
    const std::vector<AnnotatedEvent> markers = DetectFootDownMarkers(clip, feet);
    out.markers = static_cast<int>(markers.size());
    events.insert(events.end(), markers.begin(), markers.end());
  }
  std::string track_bytes;
  if (options.root_motion) {
    RootMotionSplit split = SplitRootMotion(clip, *options.root_motion);
    BakeSettings track = settings;
    track.coding = ClipCoding::kResident;  // an embedded clip is used where it lies
    track.levels = 0;
    track.embed_skeleton = true;           // the runtime binds the track by its own skeleton
    track.foot_joints.clear();
    track.per_joint_shell_cm.clear();
    track.joint_error_scale.clear();
    track.annotation_section.clear();
    if (track.target == BakeTarget::kRatio) {  // a ratio means nothing for four signals: the clip's own error instead
      track.target = BakeTarget::kMaxVirtualVertexError;
      track.value = 0.01;
    }
    // A heading error moves the character's far positions by the distance it
    // travels: the track's shell is that distance, so the target holds there.
    double reach_cm = 0.0;
    for (int f = 0; f < split.track.frame_count; ++f) {
      double squared = 0.0;
      for (int c = 0; c < split.track.channel_count(); ++c)
        if (IsTranslation(split.track.skeleton->channels[c].type)) {
          const double d = split.track.channel(c)[f] - split.track.channel(c)[0];
          squared += d * d;
        }
      reach_cm = std::max(reach_cm, 100.0 * std::sqrt(squared));
    }
    track.shell_cm = std::max(track.shell_cm, reach_cm);
    BakeResult r = BakeWaveletClip(split.track, track);
    track_bytes = std::move(r.bytes);
    out.root_motion_bytes = track_bytes.size();
    out.root_motion_error = r.error;
    out.baked = std::move(split.in_place);
  } else {
    out.baked = clip;
  }
  settings.annotation_section = WriteAnnotationSection(std::move(events), clip.frame_count, static_cast<float>(clip.sample_rate), track_bytes);
  out.result = BakeWaveletClip(out.baked, settings);
  return out;
}

}  // namespace wavanim

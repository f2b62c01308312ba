// IK foot correction (paper 002 §5.1; docs/compression.md#foot-correction).
//
// Per corrected foot the asset stores three more signals: the model-space
// difference between the foot's true position and the one the decoded angles
// give, d(t) = p(t) - p^(t), compressed like the others. At decode the foot is
// moved to p^(t) + d(t) by the analytic two-bone IK (two_bone_ik.h) on
// hip -> knee -> foot, the hip and knee being the foot's grandparent and parent.
// Footskate is measured on contact frames: frames where the original foot is
// near its lowest height and slow.
#pragma once

#include <string>
#include <vector>

#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/runtime/clip.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

// Joints named like feet: CMU LeftFoot/RightFoot, ASF lfoot/rfoot, Daz
// lFoot/rFoot, mixamo "mixamorig:LeftFoot", glTF "foot_l"/"Foot.L" (case-insensitive).
std::vector<int> DetectFeet(const Skeleton& skeleton);

// Empty when `foot` can be corrected: it has a parent and a grandparent and
// both have rotation channels; otherwise why not.
std::string CheckFootChain(const Skeleton& skeleton, int foot);

// d(t) per foot and axis: result[3 * f + a][t], metres.
std::vector<std::vector<double>> FootCorrectionSignals(const Clip& original, const Clip& decoded, const std::vector<int>& feet);
// The same from the original's joint positions (ComputeClipJointPositions), computed
// once when many candidates are compared with one original.
std::vector<std::vector<double>> FootCorrectionSignals(const std::vector<glm::dvec3>& original_positions, const Clip& decoded,
                                                       const std::vector<int>& feet);

// Applies the asset's corrections to a clip decoded by the reference decoder
// (rewrites the hip and knee rotation channels). No-op without corrections.
void ApplyFootCorrection(const WaveletClip& clip, Clip* decoded);

struct FootContactOptions {
  double height_cm = 4.0;     // above the foot's lowest height in the clip
  double speed_cm_s = 25.0;   // foot speed in the original
};

struct FootContactReport {
  int contact_frames = 0;     // summed over feet
  double mean_error_cm = 0.0; // |p - p^| on contact frames
  double max_error_cm = 0.0;
};

// The up axis (0 x, 1 y, 2 z) of the rest pose: the main axis from the feet
// (DetectFeet) to the root, or without feet the one along which the joints
// spread most.
int RestPoseUpAxis(const Skeleton& skeleton);

// Per foot, per frame: whether the foot is in contact (within
// options.height_cm of its lowest height in the clip and slower than
// options.speed_cm_s).
std::vector<std::vector<bool>> FootContactFrames(const Clip& clip, const std::vector<int>& feet, const FootContactOptions& options = {});

// Footskate on the original's contact frames.
FootContactReport MeasureFootContact(const Clip& original, const Clip& decoded, const std::vector<int>& feet,
                                     const FootContactOptions& options = {});

}  // namespace wavanim

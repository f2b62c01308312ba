// A prior trained on one skeleton posing another rig (docs/poser.md#other-rigs):
// the rig's pose and constraints are carried onto the prior's training
// skeleton by retargeting, solved there with the prior, and the solution is
// retargeted back and finished by plain IK on the rig (through its
// SolverSkeleton), so the rig meets its own constraints.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wavanim/ik/poser.h"
#include "wavanim/pose_prior/prior_asset.h"
#include "wavanim/runtime/clip.h"
#include "wavanim/runtime/skeleton.h"

namespace wavanim::cli {

struct PriorRigSolve {
  std::vector<float> values;   // the rig's channel values
  PoseSolution on_prior;       // the solve on the prior's skeleton
  PoseSolution refined;        // the IK finish on the rig
  int mapped_joints = 0;       // rig joints the retargeting paired
  double scale = 1.0;          // prior skeleton size / rig size
};

// A one-frame clip of `values` (one per channel of `skeleton`), to retarget a single pose.
Clip OneFrameClip(std::shared_ptr<const Skeleton> skeleton, std::span<const float> values);

// Only 3D point and fixed constraints cross rigs (their joints must be paired
// by the retargeting); throws wavanim::Error otherwise, or when the prior holds
// no skeleton or the two cannot be paired. `pairs` (rig joint, prior joint)
// override the pairing by names, for rigs whose names say nothing (glTF's node0...).
PriorRigSolve SolveThroughPriorSkeleton(std::shared_ptr<const Skeleton> rig, std::span<const float> current,
                                        const std::vector<Constraint>& constraints, std::shared_ptr<const PriorAsset> prior,
                                        const PoserOptions& options, int starts,
                                        const std::vector<std::pair<std::string, std::string>>& pairs = {});

}  // namespace wavanim::cli

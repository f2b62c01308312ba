// Pose vectors: the input of the pose prior (docs/pose_prior.md).
//
// A pose vector holds every Euler-angle channel of every non-root joint, in
// the skeleton's channel order: for a CMU ASF skeleton the 56 rotational DOFs
// of its 30 bones. Root translation and all root rotation (heading, and also
// pitch and roll) are left out, so the prior describes body shape only and the
// poser solves for the root freely. Angles are radians, made continuous per
// DOF: unwrapped along each clip, then each clip shifted by a multiple of 2 pi
// so its mean lies in (-pi, pi], so no +-pi wrap splits the data set.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wavanim/runtime/clip.h"

namespace wavanim {

struct PoseDof {
  std::string joint;
  ChannelType type = ChannelType::kEulerX;
  int channel = 0;  // index in the skeleton's channels
  bool has_limits = false;
  double lower = 0.0, upper = 0.0;  // radians (ASF `limits`)
};

class PoseLayout {
 public:
  // Throws wavanim::Error if the skeleton has quaternion rotation channels on
  // non-root joints (glTF, ACL): pose vectors are Euler DOFs.
  static PoseLayout FromSkeleton(const Skeleton& skeleton);
  // From a stored DOF list (a prior asset); `channel` is then meaningless
  // until the layout is matched against a skeleton.
  static PoseLayout FromDofs(std::vector<PoseDof> dofs);

  int size() const { return static_cast<int>(dofs_.size()); }
  const std::vector<PoseDof>& dofs() const { return dofs_; }
  std::string DofName(int i) const;  // "lfemur.rx"
  // FNV-1a over joint names and channel types: equal for skeletons that
  // differ only in bone lengths (CMU subjects).
  std::uint64_t Hash() const;
  bool SameLayout(const PoseLayout& other) const;

 private:
  std::vector<PoseDof> dofs_;
};

struct PoseSetOptions {
  double sample_rate = 30.0;  // poses per second taken from each clip (120 Hz near-duplicates thinned)
};

// Which DOFs of each pose were measured. A clip retargeted from a skeleton
// that lacks joints (ACCAD's has no thorax and no fingers) leaves those DOFs
// at rest; training marginalises them instead of learning the rest angles
// (docs/pose_prior.md#unmeasured-dofs).
struct MeasuredDofs {
  std::vector<std::vector<bool>> patterns;  // distinct masks, per DOF: measured
  std::vector<int> pattern_of_pose;         // per pose, into patterns; empty: every DOF of every pose
  bool complete() const { return pattern_of_pose.empty(); }
  bool Measured(Eigen::Index pose, int dof) const {
    return complete() || patterns[static_cast<std::size_t>(pattern_of_pose[static_cast<std::size_t>(pose)])][static_cast<std::size_t>(dof)];
  }
};

// The poses that share one pattern, with its measured and unmeasured DOFs:
// how training and evaluation walk a set with unmeasured DOFs. A complete
// set is one group with every DOF measured.
struct PatternGroup {
  std::vector<int> measured, unmeasured;  // DOF indices, ascending
  std::vector<Eigen::Index> poses;        // column indices, ascending
};
std::vector<PatternGroup> GroupByPattern(const MeasuredDofs& measured, int dimension, Eigen::Index pose_count);

struct PoseSet {
  PoseLayout layout;
  Eigen::MatrixXd poses;           // layout.size() x N, one pose per column
  std::vector<int> clip_of_pose;   // which input clip each column came from
  MeasuredDofs measured;           // complete unless some clip's joints were unmeasured
};

// Throws wavanim::Error naming the clip whose layout differs from the first.
PoseSet ExtractPoses(const std::vector<const Clip*>& clips, const PoseSetOptions& options = {});

// The same, with per clip the joints that were measured (by joint index;
// an empty vector: all of them). The DOFs of unmeasured joints are recorded
// in PoseSet::measured.
PoseSet ExtractPoses(const std::vector<const Clip*>& clips, const std::vector<std::vector<bool>>& measured_joints,
                     const PoseSetOptions& options = {});

// Throws wavanim::Error naming the first DOF that no pose of `set` measures:
// a prior cannot learn it (a held-out set may lack DOFs; a training set not).
void RequireEveryDofMeasured(const PoseSet& set);

// At most `cap` poses of each group (e.g. a subject: clips of one person),
// evenly thinned in pose order, so that one long-recorded group does not
// outweigh the others. group_of_clip gives each clip's group; cap <= 0 keeps
// every pose.
PoseSet CapPosesPerGroup(const PoseSet& set, const std::vector<int>& group_of_clip, int cap);

// Per-DOF [lower, upper]: the ASF limits where present, else the
// `percentile` / (100 - percentile) percentiles of the poses.
std::vector<std::pair<double, double>> DofLimits(const PoseSet& set, double percentile = 0.5);

}  // namespace wavanim

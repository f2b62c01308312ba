#include "wavanim/pose_prior/pose_set.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wavanim/base/error.h"
#include "wavanim/runtime/fnv1a.h"

namespace wavanim {

PoseLayout PoseLayout::FromSkeleton(const Skeleton& skeleton) {
  PoseLayout layout;
  for (int c = 0; c < skeleton.channel_count(); ++c) {
    const Channel& ch = skeleton.channels[c];
    const Joint& joint = skeleton.joints[ch.joint];
    if (joint.parent < 0) continue;
    if (IsQuaternion(ch.type))
      throw Error("pose vectors need Euler channels; joint '" + joint.name + "' has a quaternion track");
    if (!IsEuler(ch.type)) continue;
    PoseDof dof;
    dof.joint = joint.name;
    dof.type = ch.type;
    dof.channel = c;
    dof.has_limits = ch.has_limits;
    dof.lower = ch.lower;
    dof.upper = ch.upper;
    layout.dofs_.push_back(dof);
  }
  return layout;
}

PoseLayout PoseLayout::FromDofs(std::vector<PoseDof> dofs) {
  PoseLayout layout;
  layout.dofs_ = std::move(dofs);
  return layout;
}

std::string PoseLayout::DofName(int i) const {
  return dofs_[i].joint + "." + std::string(ChannelTypeName(dofs_[i].type));
}

std::uint64_t PoseLayout::Hash() const {
  std::uint64_t h = kFnv1aOffset;
  for (const PoseDof& d : dofs_) {
    const std::uint8_t separator = 0xff, type = static_cast<std::uint8_t>(d.type);
    h = Fnv1a64(d.joint.data(), d.joint.size(), h);
    h = Fnv1a64(&separator, 1, h);
    h = Fnv1a64(&type, 1, h);
  }
  return h;
}

bool PoseLayout::SameLayout(const PoseLayout& other) const {
  if (dofs_.size() != other.dofs_.size()) return false;
  for (std::size_t i = 0; i < dofs_.size(); ++i)
    if (dofs_[i].joint != other.dofs_[i].joint || dofs_[i].type != other.dofs_[i].type) return false;
  return true;
}

PoseSet ExtractPoses(const std::vector<const Clip*>& clips, const PoseSetOptions& options) {
  return ExtractPoses(clips, {}, options);
}

PoseSet ExtractPoses(const std::vector<const Clip*>& clips, const std::vector<std::vector<bool>>& measured_joints,
                     const PoseSetOptions& options) {
  if (!measured_joints.empty() && measured_joints.size() != clips.size())
    throw Error("measured joints are given for " + std::to_string(measured_joints.size()) + " of " + std::to_string(clips.size()) + " clips");
  if (clips.empty()) throw Error("no clips to take poses from");
  if (!(options.sample_rate > 0)) throw Error("pose sample rate must be positive");
  PoseSet set;
  set.layout = PoseLayout::FromSkeleton(*clips[0]->skeleton);
  const int d = set.layout.size();
  std::vector<std::vector<double>> columns;
  std::vector<std::vector<bool>> patterns;
  std::vector<int> pattern_of_pose;
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::size_t k = 0; k < clips.size(); ++k) {
    const Clip& clip = *clips[k];
    const PoseLayout layout = PoseLayout::FromSkeleton(*clip.skeleton);
    if (!layout.SameLayout(set.layout))
      throw Error("clip " + std::to_string(k) + " has a different pose layout (joints or DOFs) from clip 0");
    // Frames at the pose rate.
    std::vector<int> frames;
    const double step = clip.sample_rate / options.sample_rate;
    for (double f = 0; f < clip.frame_count - 0.5; f += std::max(step, 1.0)) frames.push_back(static_cast<int>(std::lround(f)));
    std::vector<std::vector<double>> clip_columns(frames.size(), std::vector<double>(d));
    for (int i = 0; i < d; ++i) {
      const auto signal = clip.channel(layout.dofs()[i].channel);
      // Unwrap along the whole clip (every frame, not only the kept ones).
      std::vector<double> unwrapped(signal.size());
      for (std::size_t f = 0; f < signal.size(); ++f)
        unwrapped[f] = f == 0 ? signal[0] : UnwrapAngle<double>(signal[f], unwrapped[f - 1]);
      double mean = 0;
      for (const int f : frames) mean += unwrapped[f];
      mean /= static_cast<double>(frames.size());
      const double shift = -two_pi * std::round(mean / two_pi);
      for (std::size_t j = 0; j < frames.size(); ++j) clip_columns[j][i] = unwrapped[frames[j]] + shift;
    }
    // This clip's measured DOFs, as one of the set's patterns.
    std::vector<bool> mask(static_cast<std::size_t>(d), true);
    if (!measured_joints.empty() && !measured_joints[k].empty()) {
      const std::vector<bool>& joints = measured_joints[k];
      if (joints.size() != clip.skeleton->joints.size()) throw Error("clip " + std::to_string(k) + ": the measured-joint mask has the wrong size");
      for (int i = 0; i < d; ++i)
        mask[static_cast<std::size_t>(i)] = joints[static_cast<std::size_t>(clip.skeleton->channels[layout.dofs()[i].channel].joint)];
    }
    std::size_t pattern = 0;
    while (pattern < patterns.size() && patterns[pattern] != mask) ++pattern;
    if (pattern == patterns.size()) patterns.push_back(mask);
    for (auto& c : clip_columns) {
      columns.push_back(std::move(c));
      set.clip_of_pose.push_back(static_cast<int>(k));
      pattern_of_pose.push_back(static_cast<int>(pattern));
    }
  }
  if (patterns.size() > 1 || (patterns.size() == 1 && std::find(patterns[0].begin(), patterns[0].end(), false) != patterns[0].end())) {
    set.measured.patterns = std::move(patterns);
    set.measured.pattern_of_pose = std::move(pattern_of_pose);
  }
  set.poses.resize(d, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j)
    for (int i = 0; i < d; ++i) set.poses(i, static_cast<Eigen::Index>(j)) = columns[j][i];
  return set;
}

void RequireEveryDofMeasured(const PoseSet& set) {
  if (set.measured.complete() || set.poses.cols() == 0) return;
  std::vector<bool> used(set.measured.patterns.size(), false);
  for (const int p : set.measured.pattern_of_pose) used[static_cast<std::size_t>(p)] = true;
  for (int i = 0; i < set.layout.size(); ++i) {
    bool anywhere = false;
    for (std::size_t p = 0; p < used.size(); ++p) anywhere = anywhere || (used[p] && set.measured.patterns[p][static_cast<std::size_t>(i)]);
    if (!anywhere) throw Error("DOF " + set.layout.DofName(i) + " is measured in no training clip");
  }
}

std::vector<std::pair<double, double>> DofLimits(const PoseSet& set, double percentile) {
  std::vector<std::pair<double, double>> limits;
  const Eigen::Index n = set.poses.cols();
  for (int i = 0; i < set.layout.size(); ++i) {
    const PoseDof& dof = set.layout.dofs()[i];
    if (dof.has_limits) {
      limits.emplace_back(dof.lower, dof.upper);
      continue;
    }
    if (n == 0) {
      limits.emplace_back(-std::numbers::pi, std::numbers::pi);
      continue;
    }
    std::vector<double> v;
    for (Eigen::Index j = 0; j < n; ++j)
      if (set.measured.Measured(j, i)) v.push_back(set.poses(i, j));
    if (v.empty()) {
      limits.emplace_back(-std::numbers::pi, std::numbers::pi);
      continue;
    }
    std::sort(v.begin(), v.end());
    auto at = [&](double p) {
      const double x = p / 100.0 * static_cast<double>(v.size() - 1);
      const std::size_t lo = static_cast<std::size_t>(std::floor(x));
      const std::size_t hi = std::min(lo + 1, v.size() - 1);
      return v[lo] + (x - static_cast<double>(lo)) * (v[hi] - v[lo]);
    };
    limits.emplace_back(at(percentile), at(100.0 - percentile));
  }
  return limits;
}

std::vector<PatternGroup> GroupByPattern(const MeasuredDofs& measured, int dimension, Eigen::Index pose_count) {
  if (measured.complete()) {
    PatternGroup all;
    for (int i = 0; i < dimension; ++i) all.measured.push_back(i);
    for (Eigen::Index j = 0; j < pose_count; ++j) all.poses.push_back(j);
    return {all};
  }
  if (static_cast<Eigen::Index>(measured.pattern_of_pose.size()) != pose_count) throw Error("measured DOFs: the pattern list does not match the poses");
  std::vector<PatternGroup> groups(measured.patterns.size());
  for (std::size_t p = 0; p < groups.size(); ++p) {
    if (static_cast<int>(measured.patterns[p].size()) != dimension) throw Error("measured DOFs: a pattern has the wrong size");
    for (int i = 0; i < dimension; ++i) (measured.patterns[p][static_cast<std::size_t>(i)] ? groups[p].measured : groups[p].unmeasured).push_back(i);
  }
  for (Eigen::Index j = 0; j < pose_count; ++j) {
    const int p = measured.pattern_of_pose[static_cast<std::size_t>(j)];
    if (p < 0 || static_cast<std::size_t>(p) >= groups.size()) throw Error("measured DOFs: a pose names no pattern");
    groups[static_cast<std::size_t>(p)].poses.push_back(j);
  }
  std::vector<PatternGroup> used;
  for (PatternGroup& g : groups)
    if (!g.poses.empty()) {
      if (g.measured.empty()) throw Error("measured DOFs: a pattern measures nothing");
      used.push_back(std::move(g));
    }
  return used;
}

PoseSet CapPosesPerGroup(const PoseSet& set, const std::vector<int>& group_of_clip, int cap) {
  if (cap <= 0) return set;
  const Eigen::Index n = set.poses.cols();
  std::vector<std::vector<Eigen::Index>> members;
  for (Eigen::Index j = 0; j < n; ++j) {
    const int clip = set.clip_of_pose[static_cast<std::size_t>(j)];
    if (clip < 0 || static_cast<std::size_t>(clip) >= group_of_clip.size()) throw Error("CapPosesPerGroup: a clip has no group");
    const int g = group_of_clip[static_cast<std::size_t>(clip)];
    if (g < 0) throw Error("CapPosesPerGroup: negative group");
    if (static_cast<std::size_t>(g) >= members.size()) members.resize(static_cast<std::size_t>(g) + 1);
    members[static_cast<std::size_t>(g)].push_back(j);
  }
  std::vector<bool> keep(static_cast<std::size_t>(n), false);
  for (const auto& m : members) {
    const std::size_t count = m.size(), kept = std::min<std::size_t>(count, static_cast<std::size_t>(cap));
    for (std::size_t i = 0; i < kept; ++i) keep[static_cast<std::size_t>(m[i * count / kept])] = true;
  }
  PoseSet out;
  out.layout = set.layout;
  std::vector<Eigen::Index> columns;
  for (Eigen::Index j = 0; j < n; ++j)
    if (keep[static_cast<std::size_t>(j)]) columns.push_back(j);
  out.poses.resize(set.poses.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t i = 0; i < columns.size(); ++i) {
    out.poses.col(static_cast<Eigen::Index>(i)) = set.poses.col(columns[i]);
    out.clip_of_pose.push_back(set.clip_of_pose[static_cast<std::size_t>(columns[i])]);
    if (!set.measured.complete()) out.measured.pattern_of_pose.push_back(set.measured.pattern_of_pose[static_cast<std::size_t>(columns[i])]);
  }
  if (!set.measured.complete()) out.measured.patterns = set.measured.patterns;
  return out;
}

}  // namespace wavanim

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
  if (clips.empty()) throw Error("no clips to take poses from");
  if (!(options.sample_rate > 0)) throw Error("pose sample rate must be positive");
  PoseSet set;
  set.layout = PoseLayout::FromSkeleton(*clips[0]->skeleton);
  const int d = set.layout.size();
  std::vector<std::vector<double>> columns;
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
    for (auto& c : clip_columns) {
      columns.push_back(std::move(c));
      set.clip_of_pose.push_back(static_cast<int>(k));
    }
  }
  set.poses.resize(d, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j)
    for (int i = 0; i < d; ++i) set.poses(i, static_cast<Eigen::Index>(j)) = columns[j][i];
  return set;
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
    std::vector<double> v(static_cast<std::size_t>(n));
    for (Eigen::Index j = 0; j < n; ++j) v[static_cast<std::size_t>(j)] = set.poses(i, j);
    std::sort(v.begin(), v.end());
    auto at = [&](double p) {
      const double x = p / 100.0 * static_cast<double>(n - 1);
      const std::size_t lo = static_cast<std::size_t>(std::floor(x));
      const std::size_t hi = std::min(lo + 1, v.size() - 1);
      return v[lo] + (x - static_cast<double>(lo)) * (v[hi] - v[lo]);
    };
    limits.emplace_back(at(percentile), at(100.0 - percentile));
  }
  return limits;
}

}  // namespace wavanim

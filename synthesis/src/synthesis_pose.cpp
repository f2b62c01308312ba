#include "wavanim/synthesis/synthesis_pose.h"

#include <cmath>

#include "wavanim/base/error.h"
#include "wavanim/bake/pose_clip_writer.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/rotation.h"

namespace wavanim {

namespace {

bool HasRotation(const Skeleton& s, int j) { return s.HasEulerRotation(j) || s.HasQuaternionRotation(j); }

void Store(const glm::dquat& q_in, double* out) {
  const glm::dquat q = q_in.w < 0.0 ? -q_in : q_in;
  out[0] = q.w, out[1] = q.x, out[2] = q.y, out[3] = q.z;
}

glm::dquat Load(const double* v) {
  const glm::dquat q(v[0], v[1], v[2], v[3]);
  const double n = glm::length(q);
  return n > 1e-12 ? q / n : glm::dquat(1.0, 0.0, 0.0, 0.0);
}

}  // namespace

SynthesisPoseLayout SynthesisPoseLayout::FromSkeleton(const Skeleton& skeleton) {
  if (skeleton.joint_count() < 2 || !HasRotation(skeleton, 0)) throw Error("synthesis: the skeleton's root has no rotation channels");
  SynthesisPoseLayout layout;
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (HasRotation(skeleton, j)) layout.joints_.push_back(j);
  if (layout.joints_.size() < 2) throw Error("synthesis: no joint below the root has rotation channels");
  return layout;
}

glm::dquat HeadingOf(const glm::dquat& q) {
  const double n = std::sqrt(q.w * q.w + q.y * q.y);
  return n > 1e-12 ? glm::dquat(q.w / n, 0.0, q.y / n, 0.0) : glm::dquat(1.0, 0.0, 0.0, 0.0);
}

void SynthesisPoseLayout::FromLocal(std::span<const TransformT<double>> local, double* pose) const {
  const glm::dquat root = local[joints_[0]].rotation;
  Store(glm::conjugate(HeadingOf(root)) * root, pose);
  for (std::size_t i = 1; i < joints_.size(); ++i) Store(local[joints_[i]].rotation, pose + 4 * i);
}

void SynthesisPoseLayout::ToLocal(const double* pose, const glm::dvec3& root_translation, const glm::dquat& heading,
                                  std::span<TransformT<double>> local) const {
  local[joints_[0]].rotation = heading * Load(pose);
  local[joints_[0]].translation = root_translation;
  for (std::size_t i = 1; i < joints_.size(); ++i) local[joints_[i]].rotation = Load(pose + 4 * i);
}

Eigen::MatrixXd ClipPoses(const Clip& clip, const SynthesisPoseLayout& layout, const std::vector<int>& frames) {
  Eigen::MatrixXd poses(layout.size(), static_cast<Eigen::Index>(frames.size()));
  std::vector<TransformT<double>> local(static_cast<std::size_t>(clip.skeleton->joint_count()));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ClipFrameLocalPose<double>(clip, frames[i], local);
    layout.FromLocal(local, poses.col(static_cast<Eigen::Index>(i)).data());
  }
  return poses;
}

void NormalizePose(Eigen::Ref<Eigen::VectorXd> pose) {
  for (Eigen::Index i = 0; i + 3 < pose.size(); i += 4) {
    auto q = pose.segment<4>(i);
    const double n = q.norm();
    if (n > 1e-12) q /= (q[0] < 0.0 ? -n : n);
    else q << 1.0, 0.0, 0.0, 0.0;
  }
}

Clip PosesToClip(std::shared_ptr<const Skeleton> skeleton_ptr, const SynthesisPoseLayout& layout, const Eigen::MatrixXd& poses, double rate,
                 const glm::dvec3& root_translation) {
  const Skeleton& s = *skeleton_ptr;
  Clip clip;
  clip.skeleton = std::move(skeleton_ptr);
  clip.sample_rate = rate;
  clip.Allocate(static_cast<int>(poses.cols()));
  std::vector<TransformT<double>> rest(static_cast<std::size_t>(s.joint_count())), local(rest.size());
  RestLocalPose<double>(s, rest);
  const glm::dquat rest_heading = HeadingOf(rest[0].rotation);
  PoseClipWriter writer(&clip);
  for (int f = 0; f < clip.frame_count; ++f) {
    local = rest;
    layout.ToLocal(poses.col(f).data(), root_translation, rest_heading, local);
    writer.Store(f, local);
  }
  return clip;
}

}  // namespace wavanim

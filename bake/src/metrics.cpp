#include "wavanim/bake/metrics.h"

#include <cmath>

#include "wavanim/bake/error.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

void ComputeModelMatrices(const Clip& clip, int frame, std::span<glm::dmat4> model) {
  std::vector<TransformT<double>> local(clip.skeleton->joints.size());
  ClipFrameLocalPose<double>(clip, frame, local);
  LocalToModel<double>(*clip.skeleton, local, model);
}

std::vector<glm::dvec3> ComputeClipJointPositions(const Clip& clip) {
  const int joints = clip.skeleton->joint_count();
  std::vector<glm::dvec3> positions(static_cast<std::size_t>(clip.frame_count) * joints);
  std::vector<TransformT<double>> local(joints);
  std::vector<glm::dmat4> model(joints);
  for (int f = 0; f < clip.frame_count; ++f) {
    ClipFrameLocalPose<double>(clip, f, local);
    LocalToModel<double>(*clip.skeleton, local, model);
    for (int j = 0; j < joints; ++j) positions[static_cast<std::size_t>(f) * joints + j] = Position(model[j]);
  }
  return positions;
}

ErrorMeasurer::ErrorMeasurer(const Clip& original, const ErrorMetricsOptions& options) : original_(original), options_(options) {
  const Skeleton& a = *original.skeleton;
  const int n = original.frame_count, joints = a.joint_count();
  if (!options.per_joint_shell_cm.empty() && static_cast<int>(options.per_joint_shell_cm.size()) != joints)
    throw Error("per-joint shell distances: one per joint expected");
  const std::vector<double> lengths = a.BoneLengths();
  double total_length = 0.0;
  for (const double l : lengths) total_length += l;
  weight_.assign(joints, total_length > 0 ? 0.0 : 1.0 / std::max(1, joints));
  if (total_length > 0)
    for (int j = 0; j < joints; ++j) weight_[j] = lengths[j] / total_length;
  // The original's model matrices, once: a search measures many candidates against them.
  model_.resize(static_cast<std::size_t>(n) * joints);
  std::vector<TransformT<double>> local(joints);
  for (int f = 0; f < n; ++f) {
    ClipFrameLocalPose<double>(original, f, local);
    LocalToModel<double>(a, local, std::span<glm::dmat4>(model_.data() + static_cast<std::size_t>(f) * joints, joints));
  }
}

ErrorReport ErrorMeasurer::Measure(const Clip& decoded) const {
  const Clip& original = original_;
  const ErrorMetricsOptions& options = options_;
  const Skeleton& a = *original.skeleton;
  const Skeleton& b = *decoded.skeleton;
  if (a.joint_count() != b.joint_count()) throw Error("cannot compare clips: different joint counts");
  for (int j = 0; j < a.joint_count(); ++j) {
    if (a.joints[j].name != b.joints[j].name || a.joints[j].parent != b.joints[j].parent)
      throw Error("cannot compare clips: joint " + std::to_string(j) + " differs ('" + a.joints[j].name + "' vs '" +
                  b.joints[j].name + "')");
  }
  if (original.frame_count != decoded.frame_count)
    throw Error("cannot compare clips: " + std::to_string(original.frame_count) + " vs " +
                std::to_string(decoded.frame_count) + " frames");

  const int n = original.frame_count, joints = a.joint_count();
  ErrorReport r;
  r.frames = n;
  r.joints = joints;
  r.per_joint_max_joint_error_cm.assign(joints, 0.0);
  r.per_joint_max_virtual_vertex_error_cm.assign(joints, 0.0);
  r.per_frame_max_joint_error_cm.assign(n, 0.0);
  r.per_frame_max_virtual_vertex_error_cm.assign(n, 0.0);

  std::vector<TransformT<double>> local(joints);
  std::vector<glm::dmat4> mb(joints);
  double weighted_sum = 0.0;
  for (int f = 0; f < n; ++f) {
    const glm::dmat4* ma = model_.data() + static_cast<std::size_t>(f) * joints;
    ClipFrameLocalPose<double>(decoded, f, local);
    LocalToModel<double>(b, local, mb);
    for (int j = 0; j < joints; ++j) {
      const double e = 100.0 * glm::length(Position(ma[j]) - Position(mb[j]));
      weighted_sum += weight_[j] * e * e;
      r.per_joint_max_joint_error_cm[j] = std::max(r.per_joint_max_joint_error_cm[j], e);
      r.per_frame_max_joint_error_cm[f] = std::max(r.per_frame_max_joint_error_cm[f], e);
      if (e > r.max_joint_error_cm) {
        r.max_joint_error_cm = e;
        r.max_joint_error_joint = j;
        r.max_joint_error_frame = f;
      }
      const double shell_m =
          0.01 * (options.per_joint_shell_cm.empty() ? options.shell_distance_cm : options.per_joint_shell_cm[j]);
      for (int k = 0; k < 3; ++k) {
        glm::dvec4 v(0.0, 0.0, 0.0, 1.0);
        v[k] = shell_m;
        const double ev = 100.0 * glm::length(glm::dvec3(ma[j] * v) - glm::dvec3(mb[j] * v));
        r.per_joint_max_virtual_vertex_error_cm[j] = std::max(r.per_joint_max_virtual_vertex_error_cm[j], ev);
        r.per_frame_max_virtual_vertex_error_cm[f] = std::max(r.per_frame_max_virtual_vertex_error_cm[f], ev);
        if (ev > r.max_virtual_vertex_error_cm) {
          r.max_virtual_vertex_error_cm = ev;
          r.max_virtual_vertex_error_joint = j;
          r.max_virtual_vertex_error_frame = f;
        }
      }
    }
  }
  r.positional_distortion_cm = std::sqrt(weighted_sum / n);
  return r;
}

ErrorReport MeasureError(const Clip& original, const Clip& decoded, const ErrorMetricsOptions& options) {
  return ErrorMeasurer(original, options).Measure(decoded);
}

}  // namespace wavanim

#include "wavanim/bake/metrics.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "wavanim/base/error.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

void ComputeModelMatrices(const Clip& clip, int frame, std::span<glm::dmat4> model) {
  std::vector<TransformT<double>> local(clip.skeleton->joints.size());
  ClipFrameLocalPose<double>(clip, frame, local);
  LocalToModel<double>(*clip.skeleton, local, model);
}

std::vector<glm::dvec3> PoseJointPositions(const Skeleton& skeleton, std::span<const float> values) {
  std::vector<TransformT<double>> local(static_cast<std::size_t>(skeleton.joint_count()));
  ComputeLocalPose<double>(skeleton, values.data(), 1, local);
  std::vector<glm::dmat4> model(local.size());
  LocalToModel<double>(skeleton, local, model);
  std::vector<glm::dvec3> positions;
  for (const glm::dmat4& m : model) positions.push_back(Position(m));
  return positions;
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

namespace {

void CheckComparable(const Clip& original, const Clip& decoded) {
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
}

}  // namespace

void ErrorMeasurer::MeasureJoint(int f, int j, const glm::dmat4& mb, double* joint_error, double* vertex_error) const {
  const int joints = original_.skeleton->joint_count();
  const glm::dmat4& ma = model_[static_cast<std::size_t>(f) * joints + j];
  *joint_error = 100.0 * glm::length(Position(ma) - Position(mb));
  const double shell_m = 0.01 * (options_.per_joint_shell_cm.empty() ? options_.shell_distance_cm : options_.per_joint_shell_cm[j]);
  double worst = 0.0;
  for (int k = 0; k < 3; ++k) {
    glm::dvec4 v(0.0, 0.0, 0.0, 1.0);
    v[k] = shell_m;
    worst = std::max(worst, 100.0 * glm::length(glm::dvec3(ma * v) - glm::dvec3(mb * v)));
  }
  *vertex_error = worst;
}

// The report from per (frame, joint) errors; with `kept`, the affected
// joints' entries come from its candidate. Sums and maxima run over frames,
// then joints, in order, whichever entries they read.
ErrorReport ErrorMeasurer::Aggregate(int n, int joints, const double* joint_error, const double* vertex_error, const Kept* kept) const {
  ErrorReport r;
  r.frames = n;
  r.joints = joints;
  r.per_joint_max_joint_error_cm.assign(joints, 0.0);
  r.per_joint_max_virtual_vertex_error_cm.assign(joints, 0.0);
  r.per_frame_max_joint_error_cm.assign(n, 0.0);
  r.per_frame_max_virtual_vertex_error_cm.assign(n, 0.0);
  // One error of joint j at frame f into its per-joint and per-frame maxima
  // and the overall maximum (the first (frame, joint) of equals).
  auto track = [](double e, int f, int j, std::vector<double>& per_joint, std::vector<double>& per_frame, double* max, int* max_joint,
                  int* max_frame) {
    per_joint[j] = std::max(per_joint[j], e);
    per_frame[f] = std::max(per_frame[f], e);
    if (e > *max) *max = e, *max_joint = j, *max_frame = f;
  };
  double weighted_sum = 0.0;
  for (int f = 0; f < n; ++f) {
    for (int j = 0; j < joints; ++j) {
      const std::size_t i = static_cast<std::size_t>(f) * joints + j;
      const bool fresh = kept && kept->affected_[j];
      const double e = fresh ? kept->candidate_joint_error_[i] : joint_error[i];
      const double ev = fresh ? kept->candidate_vertex_error_[i] : vertex_error[i];
      weighted_sum += weight_[j] * e * e;
      track(e, f, j, r.per_joint_max_joint_error_cm, r.per_frame_max_joint_error_cm, &r.max_joint_error_cm, &r.max_joint_error_joint,
            &r.max_joint_error_frame);
      track(ev, f, j, r.per_joint_max_virtual_vertex_error_cm, r.per_frame_max_virtual_vertex_error_cm, &r.max_virtual_vertex_error_cm,
            &r.max_virtual_vertex_error_joint, &r.max_virtual_vertex_error_frame);
    }
  }
  r.positional_distortion_cm = std::sqrt(weighted_sum / n);
  return r;
}

void ErrorMeasurer::MeasureAllJoints(const Clip& decoded, glm::dmat4* model, double* joint_error, double* vertex_error) const {
  const Skeleton& b = *decoded.skeleton;
  const int n = original_.frame_count, joints = b.joint_count();
  std::vector<TransformT<double>> local(joints);
  std::vector<glm::dmat4> frame_model(model ? 0 : joints);
  for (int f = 0; f < n; ++f) {
    const std::size_t row = static_cast<std::size_t>(f) * joints;
    ClipFrameLocalPose<double>(decoded, f, local);
    glm::dmat4* mb = model ? model + row : frame_model.data();
    LocalToModel<double>(b, local, std::span<glm::dmat4>(mb, joints));
    for (int j = 0; j < joints; ++j) MeasureJoint(f, j, mb[j], &joint_error[row + j], &vertex_error[row + j]);
  }
}

ErrorReport ErrorMeasurer::Measure(const Clip& decoded) const {
  CheckComparable(original_, decoded);
  const int n = original_.frame_count, joints = decoded.skeleton->joint_count();
  std::vector<double> joint_error(static_cast<std::size_t>(n) * joints), vertex_error(joint_error.size());
  MeasureAllJoints(decoded, nullptr, joint_error.data(), vertex_error.data());
  return Aggregate(n, joints, joint_error.data(), vertex_error.data());
}

ErrorReport ErrorMeasurer::Measure(const Clip& decoded, Kept* kept) const {
  CheckComparable(original_, decoded);
  const Skeleton& b = *decoded.skeleton;
  const int n = original_.frame_count, joints = b.joint_count();
  const std::size_t size = static_cast<std::size_t>(n) * joints;
  const std::size_t stride = static_cast<std::size_t>(decoded.frame_count);
  if (kept->empty() || kept->decoded_.skeleton.get() != decoded.skeleton.get()) {
    kept->decoded_ = decoded;
    kept->model_.resize(size);
    kept->joint_error_.resize(size);
    kept->vertex_error_.resize(size);
    kept->affected_.assign(joints, 0);
    MeasureAllJoints(decoded, kept->model_.data(), kept->joint_error_.data(), kept->vertex_error_.data());
    return Aggregate(n, joints, kept->joint_error_.data(), kept->vertex_error_.data());
  }
  // Against the kept clip: the joints with a changed channel, and below them.
  const int channels = b.channel_count();
  kept->changed_channel_.assign(channels, 0);
  std::vector<std::uint8_t> changed(joints, 0);
  for (int c = 0; c < channels; ++c) {
    const std::span<const float> now = decoded.channel(c), before = std::as_const(kept->decoded_).channel(c);
    if (std::memcmp(now.data(), before.data(), sizeof(float) * now.size()) != 0) {
      kept->changed_channel_[c] = 1;
      changed[b.channels[c].joint] = 1;
    }
  }
  for (int j = 0; j < joints; ++j) {  // depth-first order: a parent comes before its children
    const int p = b.joints[j].parent;
    kept->affected_[j] = changed[j] || (p >= 0 && kept->affected_[p]);
  }
  kept->candidate_ = decoded;
  kept->candidate_model_.resize(size);
  kept->candidate_joint_error_.resize(size);
  kept->candidate_vertex_error_.resize(size);
  for (int f = 0; f < n; ++f) {
    const std::size_t row = static_cast<std::size_t>(f) * joints;
    for (int j = 0; j < joints; ++j) {
      if (!kept->affected_[j]) continue;
      // The same arithmetic as LocalToModel: model = parent's model * local matrix.
      const glm::dmat4 m = ToMatrix(ComputeJointLocal<double>(b, j, decoded.frame_samples(f), stride));
      const int p = b.joints[j].parent;
      const glm::dmat4* parent = p < 0 ? nullptr : kept->affected_[p] ? &kept->candidate_model_[row + p] : &kept->model_[row + p];
      kept->candidate_model_[row + j] = parent ? *parent * m : m;
      MeasureJoint(f, j, kept->candidate_model_[row + j], &kept->candidate_joint_error_[row + j], &kept->candidate_vertex_error_[row + j]);
    }
  }
  return Aggregate(n, joints, kept->joint_error_.data(), kept->vertex_error_.data(), kept);
}

void ErrorMeasurer::Kept::Accept() {
  const int joints = static_cast<int>(affected_.size());
  if (candidate_.frame_count == 0 || joints == 0) return;
  const std::size_t n = static_cast<std::size_t>(decoded_.frame_count);
  for (std::size_t f = 0; f < n; ++f)
    for (int j = 0; j < joints; ++j) {
      if (!affected_[j]) continue;
      const std::size_t i = f * joints + j;
      model_[i] = candidate_model_[i];
      joint_error_[i] = candidate_joint_error_[i];
      vertex_error_[i] = candidate_vertex_error_[i];
    }
  for (std::size_t c = 0; c < changed_channel_.size(); ++c)
    if (changed_channel_[c]) {
      const auto from = candidate_.channel(static_cast<int>(c));
      std::memcpy(decoded_.channel(static_cast<int>(c)).data(), from.data(), sizeof(float) * from.size());
    }
  affected_.assign(joints, 0);
  changed_channel_.assign(changed_channel_.size(), 0);
}

ErrorReport MeasureError(const Clip& original, const Clip& decoded, const ErrorMetricsOptions& options) {
  return ErrorMeasurer(original, options).Measure(decoded);
}

}  // namespace wavanim

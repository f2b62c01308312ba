#include "wavanim/synthesis/synthesis_metrics.h"

#include <cmath>
#include <numbers>

#include "wavanim/base/error.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

SynthesisErrors MeasureSynthesis(const Clip& truth, const std::vector<int>& frames, const SynthesisPoseLayout& layout,
                                 const Eigen::MatrixXd& estimate, double rate) {
  const Skeleton& s = *truth.skeleton;
  const Eigen::Index n = estimate.cols();
  if (estimate.rows() != layout.size() || n != static_cast<Eigen::Index>(frames.size())) throw Error("measure synthesis: pose and frame counts differ");
  SynthesisErrors e;
  e.frames = static_cast<int>(n);
  if (n == 0) return e;
  const int nj = s.joint_count();
  std::vector<TransformT<double>> local(static_cast<std::size_t>(nj)), model(local.size()), est_local(local.size());
  std::vector<std::vector<glm::dvec3>> placed(static_cast<std::size_t>(n)), real(static_cast<std::size_t>(n));
  Eigen::VectorXd truth_pose(layout.size());
  double rms = 0.0, angle = 0.0, position = 0.0, aligned = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    ClipFrameLocalPose<double>(truth, frames[i], local);
    layout.FromLocal(local, truth_pose.data());
    double squared = 0.0;
    for (int k = 0; k < layout.joint_count(); ++k) {
      Eigen::Vector4d q = estimate.col(i).segment<4>(4 * k);
      const Eigen::Vector4d t = truth_pose.segment<4>(4 * k);
      if (q.dot(t) < 0.0) q = -q;
      squared += (q - t).squaredNorm();
      const double c = std::min(1.0, std::abs(q.normalized().dot(t)));
      angle += 2.0 * std::acos(c);
    }
    rms += std::sqrt(squared / layout.size());
    LocalToModelTransforms<double>(s, local, model);
    real[i].resize(static_cast<std::size_t>(nj));
    for (int j = 0; j < nj; ++j) real[i][j] = model[j].translation;
    const TransformT<double> root = local[layout.joints()[0]];
    est_local = local;
    layout.ToLocal(estimate.col(i).data(), root.translation, HeadingOf(root.rotation), est_local);
    LocalToModelTransforms<double>(s, est_local, model);
    placed[i].resize(static_cast<std::size_t>(nj));
    for (int j = 0; j < nj; ++j) {
      placed[i][j] = model[j].translation;
      position += glm::length(model[j].translation - real[i][j]);
    }
    est_local[layout.joints()[0]].rotation = root.rotation;
    LocalToModelTransforms<double>(s, est_local, model);
    for (int j = 0; j < nj; ++j) aligned += glm::length(model[j].translation - real[i][j]);
  }
  e.normalised_rms = rms / n;
  e.angle_deg = angle / (n * layout.joint_count()) * 180.0 / std::numbers::pi;
  e.position_cm = 100.0 * position / (n * nj);
  e.position_aligned_cm = 100.0 * aligned / (n * nj);
  if (n >= 4) {
    double jerk = 0.0, truth_jerk = 0.0;
    const double r3 = rate * rate * rate;
    for (Eigen::Index i = 3; i < n; ++i)
      for (int j = 0; j < nj; ++j) {
        jerk += glm::length(placed[i][j] - 3.0 * placed[i - 1][j] + 3.0 * placed[i - 2][j] - placed[i - 3][j]) * r3;
        truth_jerk += glm::length(real[i][j] - 3.0 * real[i - 1][j] + 3.0 * real[i - 2][j] - real[i - 3][j]) * r3;
      }
    e.jerk = jerk / ((n - 3) * nj);
    e.truth_jerk = truth_jerk / ((n - 3) * nj);
  }
  return e;
}

SynthesisErrors PoolErrors(const std::vector<SynthesisErrors>& parts) {
  SynthesisErrors p;
  for (const SynthesisErrors& e : parts) {
    const double w = e.frames;
    p.normalised_rms += w * e.normalised_rms, p.angle_deg += w * e.angle_deg, p.position_cm += w * e.position_cm;
    p.position_aligned_cm += w * e.position_aligned_cm, p.jerk += w * e.jerk, p.truth_jerk += w * e.truth_jerk;
    p.frames += e.frames;
  }
  if (p.frames > 0) {
    const double w = 1.0 / p.frames;
    p.normalised_rms *= w, p.angle_deg *= w, p.position_cm *= w, p.position_aligned_cm *= w, p.jerk *= w, p.truth_jerk *= w;
  }
  return p;
}

}  // namespace wavanim

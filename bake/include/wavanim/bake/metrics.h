// The error metrics of docs/metrics.md, in centimetres, between an original
// clip and a decoded (or re-imported) one. Both are evaluated with their own
// skeleton in model space, in double precision, at every stored frame.
//
//   positional distortion  e_p   = sqrt( 1/n sum_t sum_j (l_j / L) |p_j(t) - q_j(t)|^2 )
//   max joint error        e_max = max_t,j |p_j(t) - q_j(t)|
//   max virtual-vertex error     = max_t,j,k |M_j(t) v_k - N_j(t) v_k|,  v_k = d e_k, k = x, y, z
// with l_j the summed distance from joint j to its children and end sites in
// the original's rest pose, L = sum_j l_j, d the shell distance.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "wavanim/runtime/clip.h"

namespace wavanim {

struct ErrorMetricsOptions {
  double shell_distance_cm = 3.0;
  // Optional per-joint shell distances (cm), e.g. ACL's vertex_distance; empty = shell_distance_cm.
  std::vector<double> per_joint_shell_cm;
};

struct ErrorReport {
  int frames = 0;
  int joints = 0;
  double positional_distortion_cm = 0.0;  // e_p
  double max_joint_error_cm = 0.0;        // e_max
  int max_joint_error_joint = 0;
  int max_joint_error_frame = 0;
  double max_virtual_vertex_error_cm = 0.0;
  int max_virtual_vertex_error_joint = 0;
  int max_virtual_vertex_error_frame = 0;
  std::vector<double> per_joint_max_joint_error_cm;
  std::vector<double> per_joint_max_virtual_vertex_error_cm;
  std::vector<double> per_frame_max_joint_error_cm;
  std::vector<double> per_frame_max_virtual_vertex_error_cm;
};

// Throws wavanim::Error if the clips' joints (names, parents) or frame counts differ.
ErrorReport MeasureError(const Clip& original, const Clip& decoded, const ErrorMetricsOptions& options = {});

// The same metrics against one original, many times (a codec's search): the
// original's model matrices are computed once. Keeps a reference to `original`.
class ErrorMeasurer {
 public:
  ErrorMeasurer(const Clip& original, const ErrorMetricsOptions& options = {});
  ErrorReport Measure(const Clip& decoded) const;

 private:
  const Clip& original_;
  ErrorMetricsOptions options_;
  std::vector<double> weight_;     // l_j / L
  std::vector<glm::dmat4> model_;  // frame-major
};

// Model-space matrices of every joint at one frame (metres), double precision.
void ComputeModelMatrices(const Clip& clip, int frame, std::span<glm::dmat4> model);

// Model-space joint positions (metres) of a whole clip: frame-major,
// positions[f * joints + j].
std::vector<glm::dvec3> ComputeClipJointPositions(const Clip& clip);

}  // namespace wavanim

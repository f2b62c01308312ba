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

  // What a measurement keeps of a decoded clip, so that a candidate that
  // differs from it in a few joints' channels is measured by recomputing
  // those joints and the joints below them only (a codec's search changes one
  // signal at a time). The report is the same, bit for bit, as Measure's.
  class Kept {
   public:
    bool empty() const { return decoded_.frame_count == 0; }
    // Makes the last candidate measured against this state the kept one.
    void Accept();

   private:
    friend class ErrorMeasurer;
    Clip decoded_;                       // the kept clip's channels, to find what a candidate changes
    std::vector<glm::dmat4> model_;      // frame-major, kept clip
    std::vector<double> joint_error_, vertex_error_;  // cm per (frame, joint): |p - q|, max over the virtual vertices
    // The last candidate: its joints below a change (`affected_`), its changed
    // channels, and its recomputed entries (valid for the affected joints only).
    Clip candidate_;
    std::vector<std::uint8_t> affected_, changed_channel_;
    std::vector<glm::dmat4> candidate_model_;
    std::vector<double> candidate_joint_error_, candidate_vertex_error_;
  };
  // Measures `decoded`; with an empty `kept`, fully, and fills it (the clip is
  // kept at once); else against it (Accept() keeps the candidate).
  ErrorReport Measure(const Clip& decoded, Kept* kept) const;

 private:
  // Every joint at every frame: errors into joint_error / vertex_error (frame
  // major), model matrices into `model` (frame major) when not null.
  void MeasureAllJoints(const Clip& decoded, glm::dmat4* model, double* joint_error, double* vertex_error) const;
  // The errors of joint j at frame f, given its decoded model matrix.
  void MeasureJoint(int f, int j, const glm::dmat4& model, double* joint_error, double* vertex_error) const;
  ErrorReport Aggregate(int n, int joints, const double* joint_error, const double* vertex_error,
                        const Kept* kept = nullptr) const;

  const Clip& original_;
  ErrorMetricsOptions options_;
  std::vector<double> weight_;     // l_j / L
  std::vector<glm::dmat4> model_;  // frame-major
};

// Model-space matrices of every joint at one frame (metres), double precision.
void ComputeModelMatrices(const Clip& clip, int frame, std::span<glm::dmat4> model);

// Model-space joint positions (metres) of one pose given as channel values
// (one per channel of `skeleton`: a clip frame, a poser's solution), any rig.
std::vector<glm::dvec3> PoseJointPositions(const Skeleton& skeleton, std::span<const float> values);

// Model-space joint positions (metres) of a whole clip: frame-major,
// positions[f * joints + j].
std::vector<glm::dvec3> ComputeClipJointPositions(const Clip& clip);

}  // namespace wavanim

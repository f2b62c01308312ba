// The paper's comparison point (seed 002 §3.2): PCA compression of poses.
// The pose vector is every signal except the root translation (unwrapped
// Euler angles, rotation vectors, other translations and scales); the p
// leading eigenvectors of its covariance over the clip, the mean and the
// per-frame projections are stored; projections and the root translation are
// quantised to 16 bits with a per-component scale. Size (bytes) counts
// everything a decoder needs: 16 header + 4 (m + m p) for the mean and the
// reconstruction matrix (f32) + 8 (p + 3) scales + 2 n (p + 3).
#pragma once

#include "wavanim/bake/metrics.h"
#include "wavanim/runtime/clip.h"

namespace wavanim {

struct PcaResult {
  int components = 0;
  std::size_t bytes = 0;
  Clip decoded;
  ErrorReport error;
};

// PCA with p components (clamped to the pose dimension).
PcaResult PcaCompress(const Clip& clip, int components, const ErrorMetricsOptions& metrics = {});

}  // namespace wavanim

// Normals for clouds that come without them: the smallest principal axis of
// each point's k nearest neighbours (Eigen), turned toward the sensor.
#pragma once

#include <optional>

#include "wavanim/capture/point_cloud.h"

namespace wavanim::capture {

struct NormalEstimationOptions {
  int neighbours = 12;
  // Normals face this point (a depth camera's position); without one they
  // face away from the cloud's centroid, right for one convex-ish body.
  std::optional<glm::vec3> viewpoint;
};

// Fills cloud->normals (replacing any). Clouds of fewer than 3 points get +Y.
void EstimateNormals(PointCloud* cloud, const NormalEstimationOptions& options = {});

}  // namespace wavanim::capture

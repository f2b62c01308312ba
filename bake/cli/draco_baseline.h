// The point-cloud codec users compare with: Draco (Debian libdraco-dev),
// one frame at a time, its position quantisation chosen to match a D1 PSNR,
// normals and colours at the draco_encoder tool's defaults (8 bits each).
#pragma once

#include <cstddef>

#include "wavanim/capture/capture_metrics.h"
#include "wavanim/capture/point_cloud.h"

namespace wavanim::cli {

struct DracoResult {
  std::size_t bytes = 0;
  int position_bits = 0;
  capture::GeometryPsnr psnr;
};

// The smallest position quantisation (1..20 bits) whose decoded frame
// reaches `d1_db` against `cloud` (the 20-bit result when none does).
DracoResult DracoAtD1(const capture::PointCloud& cloud, double d1_db);

}  // namespace wavanim::cli

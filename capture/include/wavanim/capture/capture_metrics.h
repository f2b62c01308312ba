// Error metrics of the capture module (docs/capture.md#metrics).
//  - Joint position error: mean over joints and frames of the distance
//    between tracked and true joints; the paper's normalised joint error
//    divides it by the radius of the cloud's bounding ball.
//  - D1 / D2 PSNR (MPEG's point-to-point and point-to-plane geometry PSNR):
//    10 log10(peak^2 / MSE), the MSE the larger of its two directions (each
//    point's squared distance to the nearest point of the other cloud; D2:
//    that distance projected on the nearest point's normal), the peak the
//    reference's bounding-box diagonal.
#pragma once

#include <span>

#include "wavanim/capture/point_cloud.h"
#include "wavanim/runtime/clip.h"

namespace wavanim::capture {

// Mean joint position error (metres) of `tracked` against `truth`: clips of
// one skeleton, compared over their common frames; over `joints` only when
// given (e.g. the joints that carry a link, leaving out fingers).
double MeanJointError(const Clip& truth, const Clip& tracked, std::span<const int> joints = {});

struct GeometryPsnr {
  double d1_db = 0.0, d2_db = 0.0;
  double d1_mse = 0.0, d2_mse = 0.0;  // square metres
  double peak = 0.0;                  // metres
};
// `reference` needs normals for D2 of the reference-to-decoded direction;
// `decoded`'s for the other (a cloud without them counts point-to-point).
GeometryPsnr MeasureGeometryPsnr(const PointCloud& reference, const PointCloud& decoded);

// The paper's quality: both clouds rendered (each point a 2 x 2 pixel splat
// of its colour, z-buffered, on black) from `views` cameras 60 degrees
// apart on a ring around the reference at 3 m, and 20 log10(255 / RMSE)
// over every pixel of every view.
double RenderedViewPsnr(const PointCloud& reference, const PointCloud& decoded, int views = 6, int resolution = 256);

}  // namespace wavanim::capture

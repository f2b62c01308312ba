#include "wavanim/capture/capture_metrics.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "wavanim/bake/error.h"
#include "wavanim/capture/point_kd_tree.h"
#include "wavanim/capture/pose_clip.h"

namespace wavanim::capture {

double MeanJointError(const Clip& truth, const Clip& tracked) {
  if (!truth.skeleton || !tracked.skeleton || truth.skeleton->joint_count() != tracked.skeleton->joint_count())
    throw Error("joint error: the clips are not of one skeleton");
  const int frames = std::min(truth.frame_count, tracked.frame_count);
  double sum = 0.0;
  long long n = 0;
  for (int f = 0; f < frames; ++f) {
    const std::vector<glm::dvec3> a = FrameJointPositions(truth, f), b = FrameJointPositions(tracked, f);
    for (std::size_t j = 0; j < a.size(); ++j) sum += glm::distance(a[j], b[j]), ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

namespace {

// Mean squared distance from each point of `from` to its nearest in `to`
// (tree over `to`): point to point, and point to plane along `to`'s normal.
void OneWay(const PointCloud& from, const PointCloud& to, const PointKdTree& tree, double* d1, double* d2) {
  double s1 = 0.0, s2 = 0.0;
  for (const glm::vec3& p : from.positions) {
    std::uint32_t i;
    float dist2;
    if (!tree.Nearest(p, &i, &dist2)) continue;
    s1 += dist2;
    if (to.has_normals()) {
      const double e = glm::dot(glm::dvec3(p - to.positions[i]), glm::dvec3(to.normals[i]));
      s2 += e * e;
    } else {
      s2 += dist2;
    }
  }
  const double n = std::max<double>(1.0, static_cast<double>(from.size()));
  *d1 = s1 / n, *d2 = s2 / n;
}

}  // namespace

GeometryPsnr MeasureGeometryPsnr(const PointCloud& reference, const PointCloud& decoded) {
  GeometryPsnr out;
  out.peak = BoundingBox(reference.positions).diagonal();
  if (reference.size() == 0 || decoded.size() == 0) return out;
  PointKdTree ref_tree, dec_tree;
  ref_tree.Build(reference.positions);
  dec_tree.Build(decoded.positions);
  double a1, a2, b1, b2;
  OneWay(reference, decoded, dec_tree, &a1, &a2);
  OneWay(decoded, reference, ref_tree, &b1, &b2);
  out.d1_mse = std::max(a1, b1);
  out.d2_mse = std::max(a2, b2);
  auto psnr = [&](double mse) { return mse > 0 ? 10.0 * std::log10(out.peak * out.peak / mse) : 999.0; };
  out.d1_db = psnr(out.d1_mse);
  out.d2_db = psnr(out.d2_mse);
  return out;
}

}  // namespace wavanim::capture

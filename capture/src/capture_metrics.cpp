#include "wavanim/capture/capture_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "wavanim/base/error.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/capture/point_kd_tree.h"

namespace wavanim::capture {

double MeanJointError(const Clip& truth, const Clip& tracked, std::span<const int> joints) {
  if (!truth.skeleton || !tracked.skeleton || truth.skeleton->joint_count() != tracked.skeleton->joint_count())
    throw Error("joint error: the clips are not of one skeleton");
  const int frames = std::min(truth.frame_count, tracked.frame_count);
  const std::size_t joints_per_frame = static_cast<std::size_t>(truth.skeleton->joint_count());
  const std::vector<glm::dvec3> a = ComputeClipJointPositions(truth), b = ComputeClipJointPositions(tracked);  // frame-major
  double sum = 0.0;
  long long n = 0;
  for (int f = 0; f < frames; ++f) {
    const std::size_t base = static_cast<std::size_t>(f) * joints_per_frame;
    if (joints.empty()) {
      for (std::size_t j = 0; j < joints_per_frame; ++j) sum += glm::distance(a[base + j], b[base + j]), ++n;
    } else {
      for (const int j : joints) sum += glm::distance(a[base + static_cast<std::size_t>(j)], b[base + static_cast<std::size_t>(j)]), ++n;
    }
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

namespace {

std::vector<std::uint8_t> Render(const PointCloud& cloud, const glm::dmat4& view, int resolution) {
  const double focal = 0.5 * resolution / std::tan(30.0 * std::numbers::pi / 180.0);
  std::vector<std::uint8_t> image(static_cast<std::size_t>(resolution) * resolution * 3, 0);
  std::vector<float> depth(static_cast<std::size_t>(resolution) * resolution, 3.4e38f);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const glm::dvec3 v(view * glm::dvec4(glm::dvec3(cloud.positions[i]), 1.0));
    if (v.z >= -0.05) continue;
    const int x0 = static_cast<int>(std::floor(0.5 * resolution + focal * v.x / -v.z));
    const int y0 = static_cast<int>(std::floor(0.5 * resolution - focal * v.y / -v.z));
    for (int y = y0; y < y0 + 2; ++y)
      for (int x = x0; x < x0 + 2; ++x) {
        if (x < 0 || y < 0 || x >= resolution || y >= resolution) continue;
        const std::size_t at = static_cast<std::size_t>(y) * resolution + x;
        if (static_cast<float>(-v.z) >= depth[at]) continue;
        depth[at] = static_cast<float>(-v.z);
        const Rgb c = cloud.has_colors() ? cloud.colors[i] : Rgb{255, 255, 255};
        for (int k = 0; k < 3; ++k) image[3 * at + k] = c[k];
      }
  }
  return image;
}

}  // namespace

double RenderedViewPsnr(const PointCloud& reference, const PointCloud& decoded, int views, int resolution) {
  glm::dvec3 center(0.0);
  for (const glm::vec3& p : reference.positions) center += glm::dvec3(p);
  center /= std::max<double>(1.0, static_cast<double>(reference.size()));
  double sum = 0.0;
  std::size_t n = 0;
  for (int v = 0; v < views; ++v) {
    const double a = v * std::numbers::pi / 3.0;
    const glm::dmat4 view = glm::lookAt(center + glm::dvec3(3.0 * std::sin(a), 0.0, 3.0 * std::cos(a)), center, glm::dvec3(0, 1, 0));
    const std::vector<std::uint8_t> x = Render(reference, view, resolution), y = Render(decoded, view, resolution);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double d = static_cast<double>(x[i]) - y[i];
      sum += d * d;
    }
    n += x.size();
  }
  const double rmse = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(n, 1)));
  return rmse > 0 ? 20.0 * std::log10(255.0 / rmse) : 999.0;
}

}  // namespace wavanim::capture

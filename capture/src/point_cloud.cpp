#include "wavanim/capture/point_cloud.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace wavanim::capture {

namespace {
bool Finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

std::string PointCloud::Validate() const {
  if (!normals.empty() && normals.size() != positions.size())
    return std::to_string(normals.size()) + " normals for " + std::to_string(positions.size()) + " points";
  if (!colors.empty() && colors.size() != positions.size())
    return std::to_string(colors.size()) + " colours for " + std::to_string(positions.size()) + " points";
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!Finite(positions[i])) return "point " + std::to_string(i) + " is not finite";
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (!Finite(normals[i])) return "normal " + std::to_string(i) + " is not finite";
  return {};
}

float Box::diagonal() const { return glm::length(max - min); }

Box BoundingBox(const std::vector<glm::vec3>& points) {
  Box box;
  if (points.empty()) return box;
  box.min = box.max = points[0];
  for (const glm::vec3& p : points) {
    box.min = glm::min(box.min, p);
    box.max = glm::max(box.max, p);
  }
  return box;
}

Ball BoundingBall(const std::vector<glm::vec3>& points) {
  Ball ball;
  if (points.empty()) return ball;
  // Ritter: the farthest point from an arbitrary one, the farthest from that,
  // the ball on that diameter, grown to take every point outside it.
  auto farthest = [&](const glm::vec3& from) {
    std::size_t best = 0;
    float d = -1.0f;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (const float e = glm::distance(points[i], from); e > d) d = e, best = i;
    return points[best];
  };
  const glm::vec3 a = farthest(points[0]), b = farthest(a);
  ball.center = 0.5f * (a + b);
  ball.radius = 0.5f * glm::distance(a, b);
  for (const glm::vec3& p : points)
    if (const float d = glm::distance(p, ball.center); d > ball.radius) {
      const float r = 0.5f * (ball.radius + d);
      ball.center += (d - r) / d * (p - ball.center);
      ball.radius = r;
    }
  // Shrink: move the centre a little toward the farthest point and re-measure;
  // keeps the smaller ball (Ritter's ball is up to ~5 % too large).
  for (int pass = 0; pass < 32; ++pass) {
    const glm::vec3 far = farthest(ball.center);
    const glm::vec3 c = ball.center + 0.05f * (far - ball.center);
    float r = 0.0f;
    for (const glm::vec3& p : points) r = std::max(r, glm::distance(p, c));
    if (r >= ball.radius) break;
    ball.center = c;
    ball.radius = r;
  }
  return ball;
}

}  // namespace wavanim::capture

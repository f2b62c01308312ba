// A captured or synthesized point cloud: positions (metres), and optionally a
// unit normal and an 8-bit RGB colour per point, all in one world frame.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace wavanim::capture {

using Rgb = std::array<std::uint8_t, 3>;

struct PointCloud {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty, or one per position
  std::vector<Rgb> colors;         // empty, or one per position

  std::size_t size() const { return positions.size(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_colors() const { return !colors.empty(); }

  // Empty when the attribute sizes agree and every coordinate is finite;
  // otherwise the first problem ("normal 12 is not finite").
  std::string Validate() const;
};

struct Box {
  glm::vec3 min{0.0f}, max{0.0f};
  float diagonal() const;
};
Box BoundingBox(const std::vector<glm::vec3>& points);  // zero box when empty

// A small ball containing every point: Ritter's approximation (up to ~5 %
// larger than the minimum ball) refined by shrinking passes: the normaliser
// of the paper's joint error.
struct Ball {
  glm::vec3 center{0.0f};
  float radius = 0.0f;
};
Ball BoundingBall(const std::vector<glm::vec3>& points);

}  // namespace wavanim::capture

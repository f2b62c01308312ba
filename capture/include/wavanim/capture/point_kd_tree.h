// A 3-D k-d tree over a set of points (nanoflann): nearest and k-nearest
// queries by Euclidean distance. It keeps its own copy of the points and the
// index each had in the caller's array, so queries return the caller's
// indices. Not copyable (nanoflann's index points into the copy).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace wavanim::capture {

class PointKdTree {
 public:
  PointKdTree();
  ~PointKdTree();
  PointKdTree(const PointKdTree&) = delete;
  PointKdTree& operator=(const PointKdTree&) = delete;
  PointKdTree(PointKdTree&&) noexcept;
  PointKdTree& operator=(PointKdTree&&) noexcept;

  // All of `points`, or the points `points[indices[i]]` (none for no indices).
  void Build(std::span<const glm::vec3> points);
  void Build(std::span<const glm::vec3> points, std::span<const std::uint32_t> indices);
  std::size_t size() const { return points_.size(); }

  // The nearest point closer than sqrt(max_distance2): its caller index and
  // squared distance; false when none is.
  bool Nearest(const glm::vec3& query, std::uint32_t* index, float* distance2, float max_distance2 = 3.4e38f) const;
  // Up to k nearest, closest first; returns how many were found.
  std::size_t Knn(const glm::vec3& query, std::size_t k, std::uint32_t* indices, float* distances2) const;

  // For nanoflann's dataset adaptor.
  std::size_t kdtree_get_point_count() const { return points_.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return points_[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }

 private:
  struct Index;
  std::vector<glm::vec3> points_;
  std::vector<std::uint32_t> caller_index_;
  std::unique_ptr<Index> index_;
};

}  // namespace wavanim::capture

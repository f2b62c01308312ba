#include "wavanim/capture/point_kd_tree.h"

#include <nanoflann.hpp>

namespace wavanim::capture {

namespace {

// nanoflann's result-set interface for one nearest point within a bound:
// the bound prunes the search from the start (KNNResultSet starts unbounded).
class BoundedNearest {
 public:
  explicit BoundedNearest(float max_distance2) : worst_(max_distance2) {}
  std::size_t size() const { return found_ ? 1 : 0; }
  bool full() const { return true; }  // worstDist() is meaningful from the start
  bool addPoint(float distance2, std::uint32_t index) {
    if (distance2 < worst_) worst_ = distance2, index_ = index, found_ = true;
    return true;
  }
  float worstDist() const { return worst_; }
  std::uint32_t index() const { return index_; }

 private:
  float worst_;
  std::uint32_t index_ = 0;
  bool found_ = false;
};

}  // namespace

struct PointKdTree::Index {
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointKdTree>, PointKdTree, 3, std::uint32_t>;
  explicit Index(const PointKdTree& data) : tree(3, data, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {}
  Tree tree;
};

PointKdTree::PointKdTree() = default;
PointKdTree::~PointKdTree() = default;
// The index refers to the object it was built on: a moved tree is rebuilt.
PointKdTree::PointKdTree(PointKdTree&& other) noexcept : points_(std::move(other.points_)), caller_index_(std::move(other.caller_index_)) {
  other.index_.reset();
  if (!points_.empty()) index_ = std::make_unique<Index>(*this);
}
PointKdTree& PointKdTree::operator=(PointKdTree&& other) noexcept {
  if (this == &other) return *this;
  index_.reset();
  other.index_.reset();
  points_ = std::move(other.points_);
  caller_index_ = std::move(other.caller_index_);
  if (!points_.empty()) index_ = std::make_unique<Index>(*this);
  return *this;
}

void PointKdTree::Build(std::span<const glm::vec3> points) {
  index_.reset();
  points_.assign(points.begin(), points.end());
  caller_index_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) caller_index_[i] = static_cast<std::uint32_t>(i);
  if (!points_.empty()) index_ = std::make_unique<Index>(*this);
}

void PointKdTree::Build(std::span<const glm::vec3> points, std::span<const std::uint32_t> indices) {
  index_.reset();
  points_.clear();
  for (const std::uint32_t i : indices) points_.push_back(points[i]);
  caller_index_.assign(indices.begin(), indices.end());
  if (!points_.empty()) index_ = std::make_unique<Index>(*this);
}

bool PointKdTree::Nearest(const glm::vec3& query, std::uint32_t* index, float* distance2, float max_distance2) const {
  if (!index_) return false;
  BoundedNearest result(max_distance2);
  const float q[3] = {query.x, query.y, query.z};
  index_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  if (result.size() == 0) return false;
  *index = caller_index_[result.index()];
  *distance2 = result.worstDist();
  return true;
}

std::size_t PointKdTree::Knn(const glm::vec3& query, std::size_t k, std::uint32_t* indices, float* distances2) const {
  if (!index_ || k == 0) return 0;
  const float q[3] = {query.x, query.y, query.z};
  const std::size_t n = index_->tree.knnSearch(q, k, indices, distances2);
  for (std::size_t i = 0; i < n; ++i) indices[i] = caller_index_[indices[i]];
  return n;
}

}  // namespace wavanim::capture

// The paper's (n,c)-clustered k-d tree (seed 000 §3.3): the points of a
// cloud split into clusters by normal direction (latitude/longitude bins of
// the unit normal, Y up) and colour (hue bins, plus one bin for greys below
// a saturation), one k-d tree per cluster. A query searches its own
// cluster and the clusters of neighbouring normal bins, so correspondences
// agree in orientation and colour and every ICP iteration draws from the
// same subsets (which keeps its convergence monotone, the paper's
// Theorem 3.1).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wavanim/capture/point_cloud.h"
#include "wavanim/capture/point_kd_tree.h"

namespace wavanim::capture {

struct ClusteringOptions {
  int latitude_bins = 3;   // 0: normals not used
  int longitude_bins = 6;
  int hue_bins = 4;        // 0: colours not used
  float grey_saturation = 0.15f;
};

class ClusteredKdTree {
 public:
  // Clusters `cloud` (its normals and colours where present and enabled),
  // keeping the points whose `keep` entry is nonzero (all when empty).
  void Build(const PointCloud& cloud, const ClusteringOptions& options, std::span<const std::uint8_t> keep = {});

  int ClusterOf(const glm::vec3& normal, const Rgb& colour) const;
  // The nearest point to `position` among the clusters near the query's
  // normal and colour bin, closer than sqrt(max_distance2).
  bool Nearest(const glm::vec3& position, int cluster, float max_distance2, std::uint32_t* index, float* distance2) const;
  std::size_t point_count() const { return point_count_; }
  int cluster_count() const { return static_cast<int>(trees_.size()); }

 private:
  int NormalBin(const glm::vec3& n) const;
  int ColourBin(const Rgb& c) const;
  ClusteringOptions options_;
  bool use_normals_ = false, use_colours_ = false;
  int normal_bins_ = 1, colour_bins_ = 1;
  std::vector<PointKdTree> trees_;                 // normal_bin * colour_bins_ + colour_bin
  std::vector<Box> boxes_;                         // of each tree's points: skips far clusters
  std::vector<std::vector<int>> neighbours_;       // per cluster: clusters to search (itself first)
  std::size_t point_count_ = 0;
};

}  // namespace wavanim::capture

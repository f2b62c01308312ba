#include "wavanim/capture/clustered_kd_tree.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/common.hpp>

namespace wavanim::capture {

namespace {

float BoxDistance2(const Box& box, const glm::vec3& p) {
  float d2 = 0.0f;
  for (int a = 0; a < 3; ++a) {
    const float d = std::max({box.min[a] - p[a], 0.0f, p[a] - box.max[a]});
    d2 += d * d;
  }
  return d2;
}

}  // namespace

int ClusteredKdTree::NormalBin(const glm::vec3& n) const {
  if (!use_normals_) return 0;
  const float lat = std::asin(std::clamp(n.y, -1.0f, 1.0f));                 // [-pi/2, pi/2]
  const float lon = std::atan2(n.z, n.x);                                    // (-pi, pi]
  const int la = std::clamp(static_cast<int>((lat / std::numbers::pi_v<float> + 0.5f) * static_cast<float>(options_.latitude_bins)), 0, options_.latitude_bins - 1);
  const int lo = std::clamp(static_cast<int>((lon / (2 * std::numbers::pi_v<float>) + 0.5f) * static_cast<float>(options_.longitude_bins)), 0, options_.longitude_bins - 1);
  return la * options_.longitude_bins + lo;
}

int ClusteredKdTree::ColourBin(const Rgb& c) const {
  if (!use_colours_) return 0;
  const float r = c[0] / 255.0f, g = c[1] / 255.0f, b = c[2] / 255.0f;
  const float max = std::max({r, g, b}), min = std::min({r, g, b});
  const float saturation = max > 0.0f ? (max - min) / max : 0.0f;
  if (saturation < options_.grey_saturation) return options_.hue_bins;  // the grey bin
  float hue;  // [0, 6)
  if (max == r) hue = std::fmod((g - b) / (max - min) + 6.0f, 6.0f);
  else if (max == g) hue = (b - r) / (max - min) + 2.0f;
  else hue = (r - g) / (max - min) + 4.0f;
  return std::clamp(static_cast<int>(hue / 6.0f * static_cast<float>(options_.hue_bins)), 0, options_.hue_bins - 1);
}

int ClusteredKdTree::ClusterOf(const glm::vec3& normal, const Rgb& colour) const {
  return NormalBin(normal) * colour_bins_ + ColourBin(colour);
}

void ClusteredKdTree::Build(const PointCloud& cloud, const ClusteringOptions& options, std::span<const std::uint8_t> keep) {
  options_ = options;
  use_normals_ = cloud.has_normals() && options.latitude_bins > 0 && options.longitude_bins > 0;
  use_colours_ = cloud.has_colors() && options.hue_bins > 0;
  normal_bins_ = use_normals_ ? options.latitude_bins * options.longitude_bins : 1;
  colour_bins_ = use_colours_ ? options.hue_bins + 1 : 1;
  const int clusters = normal_bins_ * colour_bins_;
  std::vector<std::vector<std::uint32_t>> members(static_cast<std::size_t>(clusters));
  point_count_ = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!keep.empty() && !keep[i]) continue;
    const int c = ClusterOf(use_normals_ ? cloud.normals[i] : glm::vec3(0, 1, 0), use_colours_ ? cloud.colors[i] : Rgb{});
    members[static_cast<std::size_t>(c)].push_back(static_cast<std::uint32_t>(i));
    ++point_count_;
  }
  trees_.clear();
  trees_.resize(static_cast<std::size_t>(clusters));
  boxes_.assign(static_cast<std::size_t>(clusters), Box{});
  for (int c = 0; c < clusters; ++c) {
    trees_[static_cast<std::size_t>(c)].Build(cloud.positions, members[static_cast<std::size_t>(c)]);
    if (members[static_cast<std::size_t>(c)].empty()) continue;
    Box& box = boxes_[static_cast<std::size_t>(c)];
    box.min = box.max = cloud.positions[members[static_cast<std::size_t>(c)][0]];
    for (const std::uint32_t i : members[static_cast<std::size_t>(c)]) {
      box.min = glm::min(box.min, cloud.positions[i]);
      box.max = glm::max(box.max, cloud.positions[i]);
    }
  }
  // Neighbours: the 3 x 3 normal bins around (longitude wraps; at a polar
  // row every longitude is adjacent), in the same colour bin; greys are
  // searched from every colour since a shaded colour loses its saturation.
  neighbours_.assign(static_cast<std::size_t>(clusters), {});
  for (int n = 0; n < normal_bins_; ++n) {
    std::vector<int> normal_neighbours{n};
    if (use_normals_) {
      const int la = n / options.longitude_bins, lo = n % options.longitude_bins;
      for (int dla = -1; dla <= 1; ++dla) {
        const int l = la + dla;
        if (l < 0 || l >= options.latitude_bins) continue;
        const bool polar = l == 0 || l == options.latitude_bins - 1;
        for (int dlo = -options.longitude_bins; dlo <= options.longitude_bins; ++dlo) {
          if (!polar && std::abs(dlo) > 1) continue;
          const int m = l * options.longitude_bins + ((lo + dlo) % options.longitude_bins + options.longitude_bins) % options.longitude_bins;
          if (std::find(normal_neighbours.begin(), normal_neighbours.end(), m) == normal_neighbours.end()) normal_neighbours.push_back(m);
        }
      }
    }
    for (int col = 0; col < colour_bins_; ++col) {
      std::vector<int>& list = neighbours_[static_cast<std::size_t>(n * colour_bins_ + col)];
      for (const int m : normal_neighbours) {
        list.push_back(m * colour_bins_ + col);
        if (use_colours_ && col != options.hue_bins) list.push_back(m * colour_bins_ + options.hue_bins);
      }
    }
  }
}

bool ClusteredKdTree::Nearest(const glm::vec3& position, int cluster, float max_distance2, std::uint32_t* index, float* distance2) const {
  bool found = false;
  float best = max_distance2;
  for (const int c : neighbours_[static_cast<std::size_t>(cluster)]) {
    const PointKdTree& tree = trees_[static_cast<std::size_t>(c)];
    if (tree.size() == 0 || BoxDistance2(boxes_[static_cast<std::size_t>(c)], position) >= best) continue;
    std::uint32_t i;
    float d2;
    if (tree.Nearest(position, &i, &d2, best)) {
      best = d2, *index = i, found = true;
    }
  }
  if (found) *distance2 = best;
  return found;
}

}  // namespace wavanim::capture

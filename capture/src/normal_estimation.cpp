#include "wavanim/capture/normal_estimation.h"

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>

#include "wavanim/capture/point_kd_tree.h"

namespace wavanim::capture {

namespace {
Eigen::Vector3d ToEigen(const glm::vec3& p) { return {p.x, p.y, p.z}; }
}  // namespace

void EstimateNormals(PointCloud* cloud, const NormalEstimationOptions& options) {
  const std::size_t n = cloud->size();
  cloud->normals.assign(n, glm::vec3(0.0f, 1.0f, 0.0f));
  if (n < 3) return;
  PointKdTree tree;
  tree.Build(cloud->positions);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max(options.neighbours, 3)), n);
  glm::vec3 centroid(0.0f);
  for (const glm::vec3& p : cloud->positions) centroid += p;
  centroid /= static_cast<float>(n);
  std::vector<std::uint32_t> index(k);
  std::vector<float> d2(k);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3& p = cloud->positions[i];
    const std::size_t found = tree.Knn(p, k, index.data(), d2.data());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < found; ++j) mean += ToEigen(cloud->positions[index[j]]);
    mean /= static_cast<double>(found);
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j < found; ++j) {
      const Eigen::Vector3d d = ToEigen(cloud->positions[index[j]]) - mean;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);
    const Eigen::Vector3d axis = solver.eigenvectors().col(0);  // eigenvalues ascending
    glm::vec3 normal(static_cast<float>(axis.x()), static_cast<float>(axis.y()), static_cast<float>(axis.z()));
    if (!(glm::length(normal) > 0.5f)) normal = glm::vec3(0.0f, 1.0f, 0.0f);
    const glm::vec3 toward = options.viewpoint ? *options.viewpoint - p : p - centroid;
    if (glm::dot(normal, toward) < 0.0f) normal = -normal;
    cloud->normals[i] = glm::normalize(normal);
  }
}

}  // namespace wavanim::capture

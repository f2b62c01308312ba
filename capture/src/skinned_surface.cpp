#include "wavanim/capture/skinned_surface.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "wavanim/base/error.h"
#include "wavanim/bake/random_normal.h"

namespace wavanim::capture {

namespace {
constexpr std::uint64_t kMeshSurface = 21;
}  // namespace

SkinnedSurface::SkinnedSurface(std::vector<SkinnedMesh> meshes, const std::string& file) : meshes_(std::move(meshes)) {
  textures_.resize(meshes_.size());
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    if (meshes_[m].texture.empty() || meshes_[m].uvs.empty()) continue;
    if (std::string e = DecodeRgbImage(meshes_[m].texture, std::uint64_t{1} << 26, &textures_[m]); !e.empty())
      throw ImportError(file, "texture of mesh " + std::to_string(m), e);
  }
}

std::vector<SurfacePoint> SkinnedSurface::Sample(std::span<const glm::dmat4> model, int count, std::uint64_t seed, std::uint64_t frame_index) const {
  // Skinned vertices of every mesh, and the triangles' cumulative areas.
  struct Posed {
    std::vector<glm::dvec3> positions, normals;
  };
  std::vector<Posed> posed(meshes_.size());
  std::vector<double> cumulative;
  std::vector<std::pair<std::size_t, std::size_t>> triangle;  // mesh, first index
  double area = 0.0;
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    const SkinnedMesh& mesh = meshes_[m];
    Posed& p = posed[m];
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      glm::dmat4 skin(0.0);
      for (int k = 0; k < 4; ++k) {
        const int j = mesh.joints[v][static_cast<std::size_t>(k)];
        skin += static_cast<double>(mesh.weights[v][k]) * (model[static_cast<std::size_t>(j)] * glm::dmat4(mesh.inverse_bind[static_cast<std::size_t>(j)]));
      }
      p.positions.emplace_back(skin * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0));
      if (!mesh.normals.empty()) {
        const glm::dvec3 n(skin * glm::dvec4(glm::dvec3(mesh.normals[v]), 0.0));
        p.normals.push_back(glm::length(n) > 0 ? glm::normalize(n) : glm::dvec3(0, 1, 0));
      }
    }
    for (std::size_t t = 0; t + 2 < mesh.triangles.size(); t += 3) {
      const glm::dvec3& a = p.positions[mesh.triangles[t]];
      const glm::dvec3& b = p.positions[mesh.triangles[t + 1]];
      const glm::dvec3& c = p.positions[mesh.triangles[t + 2]];
      area += 0.5 * glm::length(glm::cross(b - a, c - a));
      cumulative.push_back(area);
      triangle.emplace_back(m, t);
    }
  }
  std::vector<SurfacePoint> out;
  if (triangle.empty() || !(area > 0)) return out;
  RandomNormal rng = RandomNormal::Stream(seed, kMeshSurface, frame_index);
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), rng.Uniform() * area) - cumulative.begin()),
                                                triangle.size() - 1);
    const auto [m, t] = triangle[k];
    const SkinnedMesh& mesh = meshes_[m];
    const Posed& p = posed[m];
    const std::uint32_t ia = mesh.triangles[t], ib = mesh.triangles[t + 1], ic = mesh.triangles[t + 2];
    // Uniform on the triangle: barycentric (1 - sqrt(r1), sqrt(r1)(1 - r2), sqrt(r1) r2).
    const double r1 = std::sqrt(rng.Uniform()), r2 = rng.Uniform();
    const double wa = 1.0 - r1, wb = r1 * (1.0 - r2), wc = r1 * r2;
    SurfacePoint s;
    s.position = wa * p.positions[ia] + wb * p.positions[ib] + wc * p.positions[ic];
    const glm::dvec3 face = glm::cross(p.positions[ib] - p.positions[ia], p.positions[ic] - p.positions[ia]);
    glm::dvec3 n = p.normals.empty() ? face : wa * p.normals[ia] + wb * p.normals[ib] + wc * p.normals[ic];
    if (!(glm::length(n) > 0)) n = glm::dvec3(0, 1, 0);
    s.normal = glm::normalize(n);
    glm::vec3 colour(mesh.base_colour);
    if (const RgbImage& tex = textures_[m]; !tex.pixels.empty()) {
      const glm::vec2 uv = static_cast<float>(wa) * mesh.uvs[ia] + static_cast<float>(wb) * mesh.uvs[ib] + static_cast<float>(wc) * mesh.uvs[ic];
      auto wrap = [](float x, int size) { return std::clamp(static_cast<int>((x - std::floor(x)) * static_cast<float>(size)), 0, size - 1); };
      const std::size_t at = (static_cast<std::size_t>(wrap(uv.y, tex.height)) * tex.width + static_cast<std::size_t>(wrap(uv.x, tex.width))) * 3;
      colour *= glm::vec3(tex.pixels[at], tex.pixels[at + 1], tex.pixels[at + 2]) / 255.0f;
    }
    for (int c = 0; c < 3; ++c) s.colour[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::clamp(std::lround(255.0f * colour[c]), 0L, 255L));
    out.push_back(s);
  }
  return out;
}

}  // namespace wavanim::capture

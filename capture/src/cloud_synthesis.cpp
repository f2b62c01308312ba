#include "wavanim/capture/cloud_synthesis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "wavanim/bake/metrics.h"
#include "wavanim/bake/random_normal.h"

namespace wavanim::capture {

namespace {

enum Purpose : std::uint64_t { kSurface = 11, kNoise = 12, kHoles = 13, kDrop = 14 };

// Two unit vectors perpendicular to a capsule's axis: its texture's angle origin.
void AxisFrame(const glm::dvec3& d, glm::dvec3* u, glm::dvec3* w) {
  const glm::dvec3 other = std::abs(d.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  *u = glm::normalize(glm::cross(d, other));
  *w = glm::cross(d, *u);
}

Rgb Texture(const Capsule& c, double angle, double along) {
  // Stripes around and bands along the bone, so that a link's twist and
  // slide show in its colours as they would on clothing.
  const double f = 0.72 + 0.18 * std::sin(3.0 * angle) + 0.10 * std::cos(2.0 * std::numbers::pi * along / 0.12);
  Rgb out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(std::clamp(std::lround(c.colour[k] * f), 0L, 255L));
  return out;
}

}  // namespace

std::vector<DepthCamera> RingOfCameras(const glm::dvec3& center, double body_height, double floor_y, int count, double distance) {
  std::vector<DepthCamera> cameras(static_cast<std::size_t>(std::max(count, 0)));
  distance = std::max(distance, 1.7 * body_height);  // the whole body inside the 60 degree view
  const double y = floor_y + 0.72 * body_height;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * std::numbers::pi * i / count;
    cameras[i].position = glm::dvec3(center.x + distance * std::sin(a), y, center.z + distance * std::cos(a));
    cameras[i].target = glm::dvec3(center.x, floor_y + 0.5 * body_height, center.z);
  }
  return cameras;
}

std::vector<SurfacePoint> SampleCapsuleSurface(const ArticulatedBody& body, std::span<const glm::dmat4> model, int count, std::uint64_t seed,
                                               std::uint64_t frame_index) {
  // World capsules and their areas.
  struct WorldCapsule {
    glm::dvec3 a, b, u, w;
    double radius, length;
    const Capsule* source;
    int link;
  };
  std::vector<WorldCapsule> capsules;
  std::vector<double> cumulative_area;
  double area = 0.0;
  for (std::size_t l = 0; l < body.links().size(); ++l) {
    const BodyLink& link = body.links()[l];
    const glm::dmat4& m = model[static_cast<std::size_t>(link.joint)];
    for (const Capsule& c : link.capsules) {
      WorldCapsule wc;
      wc.a = glm::dvec3(m * glm::dvec4(c.a, 1.0));
      wc.b = glm::dvec3(m * glm::dvec4(c.b, 1.0));
      wc.length = glm::length(wc.b - wc.a);
      AxisFrame(wc.length > 0 ? (wc.b - wc.a) / wc.length : glm::dvec3(0, 1, 0), &wc.u, &wc.w);
      // The texture's angle is measured in the carrier's frame, so it turns with the bone.
      const glm::dvec3 d_local = glm::normalize(c.b - c.a);
      glm::dvec3 u_local, w_local;
      AxisFrame(d_local, &u_local, &w_local);
      wc.u = glm::normalize(glm::dvec3(m * glm::dvec4(u_local, 0.0)));
      wc.w = glm::normalize(glm::dvec3(m * glm::dvec4(w_local, 0.0)));
      wc.radius = c.radius;
      wc.source = &c;
      wc.link = static_cast<int>(l);
      area += 2.0 * std::numbers::pi * c.radius * wc.length + 4.0 * std::numbers::pi * c.radius * c.radius;
      cumulative_area.push_back(area);
      capsules.push_back(wc);
    }
  }
  // Candidates on the union of the capsules' surfaces.
  RandomNormal rng = RandomNormal::Stream(seed, kSurface, frame_index);
  std::vector<SurfacePoint> surface;
  surface.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double pick = rng.Uniform() * area;
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::lower_bound(cumulative_area.begin(), cumulative_area.end(), pick) - cumulative_area.begin()), capsules.size() - 1);
    const WorldCapsule& c = capsules[k];
    const double cylinder = 2.0 * std::numbers::pi * c.radius * c.length;
    const double theta = 2.0 * std::numbers::pi * rng.Uniform();
    SurfacePoint p;
    double along;
    if (rng.Uniform() * (cylinder + 4.0 * std::numbers::pi * c.radius * c.radius) < cylinder) {
      const double t = rng.Uniform();
      p.normal = std::cos(theta) * c.u + std::sin(theta) * c.w;
      p.position = c.a + t * (c.b - c.a) + c.radius * p.normal;
      along = t * c.length;
    } else {
      const double z = 2.0 * rng.Uniform() - 1.0, s = std::sqrt(std::max(0.0, 1.0 - z * z));
      const glm::dvec3 d = c.length > 0 ? (c.b - c.a) / c.length : glm::dvec3(0, 1, 0);
      p.normal = z * d + s * (std::cos(theta) * c.u + std::sin(theta) * c.w);
      p.position = (z >= 0 ? c.b : c.a) + c.radius * p.normal;
      along = z >= 0 ? c.length + c.radius * z : c.radius * z;
    }
    p.colour = Texture(*c.source, theta, along);
    bool inside = false;
    for (std::size_t o = 0; o < capsules.size() && !inside; ++o)
      inside = o != k && SegmentDistance(p.position, capsules[o].a, capsules[o].b) < capsules[o].radius - 1e-4;
    if (!inside) surface.push_back(p);
  }
  return surface;
}

PointCloud SeenByCameras(std::span<const SurfacePoint> surface, std::span<const DepthCamera> cameras, const CloudSynthesisOptions& options,
                         std::uint64_t frame_index) {
  // Visibility: per camera, the nearest candidate depth in each pixel; a
  // point facing the camera and within `tolerance` of it is seen.
  constexpr double kTolerance = 0.015;
  std::vector<int> seen_by(surface.size(), -1);
  RandomNormal holes = RandomNormal::Stream(options.seed, kHoles, frame_index);
  for (std::size_t ci = 0; ci < cameras.size(); ++ci) {
    const DepthCamera& cam = cameras[ci];
    const glm::dmat4 view = glm::lookAt(cam.position, cam.target, glm::dvec3(0, 1, 0));
    const double focal = 0.5 * cam.resolution / std::tan(0.5 * cam.fov_degrees * std::numbers::pi / 180.0);
    const int res = cam.resolution;
    std::vector<double> depth(static_cast<std::size_t>(res * res), 1e30);
    std::vector<int> pixel(surface.size(), -1);
    std::vector<double> point_depth(surface.size(), 0.0);
    for (std::size_t i = 0; i < surface.size(); ++i) {
      if (glm::dot(surface[i].normal, cam.position - surface[i].position) <= 0.0) continue;
      const glm::dvec3 v(view * glm::dvec4(surface[i].position, 1.0));
      if (v.z >= -0.05) continue;
      const int x = static_cast<int>(std::floor(0.5 * res + focal * v.x / -v.z));
      const int y = static_cast<int>(std::floor(0.5 * res + focal * v.y / -v.z));
      if (x < 0 || y < 0 || x >= res || y >= res) continue;
      pixel[i] = y * res + x;
      point_depth[i] = -v.z;
      depth[pixel[i]] = std::min(depth[pixel[i]], -v.z);
    }
    const int tiles = (res + 7) / 8;
    std::vector<char> hole(static_cast<std::size_t>(tiles * tiles));
    for (char& h : hole) h = holes.Uniform() < options.holes;
    for (std::size_t i = 0; i < surface.size(); ++i) {
      if (pixel[i] < 0 || seen_by[i] >= 0) continue;
      const int x = pixel[i] % res, y = pixel[i] / res;
      if (hole[static_cast<std::size_t>((y / 8) * tiles + x / 8)]) continue;
      if (point_depth[i] <= depth[pixel[i]] + kTolerance) seen_by[i] = static_cast<int>(ci);
    }
  }
  std::vector<std::uint32_t> visible;
  for (std::size_t i = 0; i < surface.size(); ++i)
    if (seen_by[i] >= 0) visible.push_back(static_cast<std::uint32_t>(i));
  // `points` of them, then the drop: both by a seeded partial shuffle.
  RandomNormal pick = RandomNormal::Stream(options.seed, kDrop, frame_index);
  const std::size_t wanted = std::min<std::size_t>(visible.size(), static_cast<std::size_t>(std::max(options.points, 0)));
  const std::size_t kept = static_cast<std::size_t>(std::llround(static_cast<double>(wanted) * (1.0 - std::clamp(options.drop, 0.0, 1.0))));
  for (std::size_t i = 0; i < kept; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(pick.Uniform() * static_cast<double>(visible.size() - i));
    std::swap(visible[i], visible[std::min(j, visible.size() - 1)]);
  }
  visible.resize(kept);
  std::sort(visible.begin(), visible.end());
  RandomNormal noise = RandomNormal::Stream(options.seed, kNoise, frame_index);
  PointCloud cloud;
  cloud.positions.reserve(kept);
  cloud.normals.reserve(kept);
  cloud.colors.reserve(kept);
  for (const std::uint32_t i : visible) {
    const SurfacePoint& p = surface[i];
    const glm::dvec3 ray = glm::normalize(p.position - cameras[static_cast<std::size_t>(seen_by[i])].position);
    const glm::dvec3 q = p.position + 0.01 * options.noise_cm * noise.Normal() * ray;
    cloud.positions.emplace_back(q);
    cloud.normals.emplace_back(p.normal);
    cloud.colors.push_back(p.colour);
  }
  return cloud;
}

std::vector<DepthCamera> RingOfCamerasAround(const Clip& clip, double body_height, int count, double distance) {
  const std::vector<glm::dvec3> joints = ComputeClipJointPositions(clip);
  glm::dvec3 center(0.0);
  double floor_y = 1e30;
  for (const glm::dvec3& p : joints) center += p, floor_y = std::min(floor_y, p.y);
  center /= std::max<double>(1.0, static_cast<double>(joints.size()));
  return RingOfCameras(center, body_height, joints.empty() ? 0.0 : floor_y, count, distance);
}

PointCloud SynthesizeCloud(const ArticulatedBody& body, std::span<const glm::dmat4> model, std::span<const DepthCamera> cameras,
                           const CloudSynthesisOptions& options, std::uint64_t frame_index) {
  const std::vector<SurfacePoint> surface = SampleCapsuleSurface(body, model, std::max(3 * options.points, 1000), options.seed, frame_index);
  return SeenByCameras(surface, cameras, options, frame_index);
}

Clip SubsampleClip(const Clip& clip, double rate) {
  if (!(rate > 0.0) || rate >= clip.sample_rate || clip.frame_count < 2) return clip;
  const int frames = static_cast<int>(std::floor(clip.duration() * rate + 1e-6)) + 1;  // 0.4 s x 30 Hz is 11.99999...
  Clip out;
  out.skeleton = clip.skeleton;
  out.sample_rate = rate;
  out.Allocate(frames);
  for (int f = 0; f < frames; ++f) {
    const int source = std::min(clip.frame_count - 1, static_cast<int>(std::lround(f / rate * clip.sample_rate)));
    for (int c = 0; c < clip.channel_count(); ++c) out.channel(c)[f] = clip.value(c, source);
  }
  return out;
}

Clip ClipFrames(const Clip& clip, int first, int count) {
  first = std::clamp(first, 0, clip.frame_count);
  count = std::clamp(count, 0, clip.frame_count - first);
  Clip out;
  out.skeleton = clip.skeleton;
  out.sample_rate = clip.sample_rate;
  out.Allocate(count);
  for (int c = 0; c < clip.channel_count(); ++c)
    for (int f = 0; f < count; ++f) out.channel(c)[f] = clip.value(c, first + f);
  return out;
}

std::string CamerasJson(std::span<const DepthCamera> cameras, double rate, const CloudSynthesisOptions& options) {
  nlohmann::ordered_json j;
  j["rate"] = rate;
  j["points"] = options.points;
  j["drop"] = options.drop;
  j["noise_cm"] = options.noise_cm;
  j["holes"] = options.holes;
  j["seed"] = options.seed;
  j["cameras"] = nlohmann::ordered_json::array();
  for (const DepthCamera& c : cameras)
    j["cameras"].push_back({{"position", {c.position.x, c.position.y, c.position.z}},
                            {"target", {c.target.x, c.target.y, c.target.z}},
                            {"fov_degrees", c.fov_degrees},
                            {"resolution", c.resolution}});
  return j.dump(2) + "\n";
}

}  // namespace wavanim::capture

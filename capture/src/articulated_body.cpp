#include "wavanim/capture/articulated_body.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include "wavanim/base/error.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim::capture {

double SegmentDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

namespace {

// Radii of a 1.75 m body by humanoid role (metres), scaled to the skeleton's
// height; a bone of no known role gets 16 % of its length within these limits.
constexpr double kTorsoRadius = 0.125, kHeadRadius = 0.095;
constexpr double kMinRadius = 0.015, kMaxLimbRadius = 0.06;

struct Role {
  HumanoidBone bone;
  double radius;
  Rgb colour;
};
constexpr Role kRoles[] = {
    {HumanoidBone::kThigh, 0.072, {60, 70, 140}},   {HumanoidBone::kShin, 0.052, {60, 70, 140}},
    {HumanoidBone::kFoot, 0.040, {50, 45, 40}},     {HumanoidBone::kUpperArm, 0.045, {200, 60, 50}},
    {HumanoidBone::kForeArm, 0.037, {225, 180, 150}}, {HumanoidBone::kHand, 0.030, {225, 180, 150}},
    {HumanoidBone::kHead, kHeadRadius, {230, 190, 160}},
};
constexpr Rgb kTorsoColour{200, 60, 50}, kOtherColour{190, 170, 150};

}  // namespace

ArticulatedBody ArticulatedBody::FromSkeleton(const Skeleton& s, const BodyOptions& options) {
  const int n = s.joint_count();
  std::vector<TransformT<double>> local(static_cast<std::size_t>(n));
  RestLocalPose<double>(s, local);
  std::vector<glm::dmat4> model(static_cast<std::size_t>(n));
  LocalToModel<double>(s, local, model);
  // The body's size: the largest extent of the rest pose along any axis (a
  // rest pose need not stand along Y: a glTF's Z-up root exported to BVH
  // rests lying down; a T-pose's arm span is about its height).
  glm::dvec3 low(1e30), high(-1e30);
  auto extend = [&](const glm::dvec3& p) { low = glm::min(low, p), high = glm::max(high, p); };
  for (int j = 0; j < n; ++j) extend(glm::dvec3(model[j][3]));
  for (const EndSite& e : s.end_sites) extend(glm::dvec3(model[e.parent] * glm::dvec4(glm::dvec3(e.offset), 1.0)));
  ArticulatedBody body;
  const glm::dvec3 extent = high - low;
  body.height_ = std::max({extent.x, extent.y, extent.z});
  if (!(body.height_ > 0)) body.height_ = 1.0;
  const double scale = std::clamp(body.height_ / 1.75, 0.3, 3.0);

  // Carrier: the joint itself when it rotates (or is the root), else its parent's carrier.
  std::vector<int> carrier(static_cast<std::size_t>(n));
  std::vector<int> child_count(static_cast<std::size_t>(n), 0);
  for (int j = 0; j < n; ++j) {
    const bool rotates = s.HasEulerRotation(j) || s.HasQuaternionRotation(j);
    carrier[j] = (rotates || s.joints[j].parent < 0) ? j : carrier[s.joints[j].parent];
    if (s.joints[j].parent >= 0) ++child_count[s.joints[j].parent];
  }
  // Torso: the root and every ancestor of a joint where the body branches.
  std::vector<bool> torso(static_cast<std::size_t>(n), false);
  for (int j = 0; j < n; ++j)
    if (child_count[j] >= 2 || s.joints[j].parent < 0)
      for (int k = j; k >= 0; k = s.joints[k].parent) torso[k] = true;
  // Role radii and colours where the names give them.
  std::vector<double> role_radius(static_cast<std::size_t>(n), 0.0);
  std::vector<Rgb> role_colour(static_cast<std::size_t>(n), kOtherColour);
  for (const Role& r : kRoles)
    for (const int j : FindHumanoidBone(s, r.bone))
      if (j >= 0) role_radius[j] = r.radius * scale, role_colour[j] = r.colour;

  std::vector<int> link_of_carrier(static_cast<std::size_t>(n), -1);
  auto add_bone = [&](int j, const glm::dvec3& offset) {
    const double length = glm::length(offset);
    if (length < options.min_bone_fraction * body.height_) return;
    const int c = carrier[j];
    if (link_of_carrier[c] < 0) {
      link_of_carrier[c] = static_cast<int>(body.links_.size());
      BodyLink link;
      link.joint = c;
      link.name = s.joints[c].name;
      body.links_.push_back(std::move(link));
    }
    const glm::dmat4 to_carrier = glm::inverse(model[c]) * model[j];
    Capsule cap;
    cap.a = glm::dvec3(to_carrier * glm::dvec4(0, 0, 0, 1));
    cap.b = glm::dvec3(to_carrier * glm::dvec4(offset, 1.0));
    const bool is_torso = torso[j] || torso[c];
    cap.radius = role_radius[j] > 0 ? role_radius[j] : is_torso ? kTorsoRadius * scale : std::clamp(0.16 * length, kMinRadius * scale, kMaxLimbRadius * scale);
    cap.colour = role_radius[j] > 0 ? role_colour[j] : is_torso ? kTorsoColour : kOtherColour;
    body.links_[static_cast<std::size_t>(link_of_carrier[c])].capsules.push_back(cap);
  };
  // In joint order, so that a link's parent link is created first.
  for (int j = 0; j < n; ++j) {
    for (int k = j + 1; k < n; ++k)
      if (s.joints[k].parent == j) add_bone(j, glm::dvec3(local[k].translation));
    for (const EndSite& e : s.end_sites)
      if (e.parent == j) add_bone(j, glm::dvec3(e.offset) * glm::dvec3(local[j].scale));
  }
  if (body.links_.empty()) throw Error("the skeleton has no bone long enough for a capsule link");
  // Links are created in carrier order, which is joint order: parents first.
  std::stable_sort(body.links_.begin(), body.links_.end(), [](const BodyLink& x, const BodyLink& y) { return x.joint < y.joint; });
  std::fill(link_of_carrier.begin(), link_of_carrier.end(), -1);
  for (std::size_t l = 0; l < body.links_.size(); ++l) link_of_carrier[body.links_[l].joint] = static_cast<int>(l);
  body.link_of_joint_.assign(static_cast<std::size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    int k = j;
    while (k >= 0 && link_of_carrier[k] < 0) k = s.joints[k].parent;
    body.link_of_joint_[j] = k >= 0 ? link_of_carrier[k] : 0;  // above the first link: moves with the root link
  }
  for (std::size_t l = 0; l < body.links_.size(); ++l) {
    BodyLink& link = body.links_[l];
    const int parent_joint = s.joints[link.joint].parent;
    link.parent = parent_joint >= 0 ? body.link_of_joint_[parent_joint] : -1;
    if (link.parent == static_cast<int>(l)) link.parent = -1;
    if (link.parent >= 0) body.links_[static_cast<std::size_t>(link.parent)].children.push_back(static_cast<int>(l));
  }
  return body;
}

double ArticulatedBody::SurfaceDistance(int l, const glm::dvec3& p, std::span<const glm::dmat4> model) const {
  const BodyLink& link = links_[static_cast<std::size_t>(l)];
  const glm::dmat4& m = model[static_cast<std::size_t>(link.joint)];
  double best = 1e30;
  for (const Capsule& c : link.capsules) {
    const glm::dvec3 a(m * glm::dvec4(c.a, 1.0)), b(m * glm::dvec4(c.b, 1.0));
    best = std::min(best, SegmentDistance(p, a, b) - c.radius);
  }
  return best;
}

std::vector<int> ArticulatedBody::Segment(std::span<const glm::vec3> points, std::span<const glm::dmat4> model, std::vector<float>* distance) const {
  // The capsules in world space once, as floats: this runs on every point of every frame.
  struct World {
    glm::vec3 a, ab;
    float inv_len2, radius;
    int link;
  };
  std::vector<World> world;
  for (std::size_t l = 0; l < links_.size(); ++l) {
    const glm::dmat4& m = model[static_cast<std::size_t>(links_[l].joint)];
    for (const Capsule& c : links_[l].capsules) {
      const glm::vec3 a(glm::dvec3(m * glm::dvec4(c.a, 1.0))), b(glm::dvec3(m * glm::dvec4(c.b, 1.0)));
      const float len2 = glm::dot(b - a, b - a);
      world.push_back({a, b - a, len2 > 0 ? 1.0f / len2 : 0.0f, static_cast<float>(c.radius), static_cast<int>(l)});
    }
  }
  std::vector<int> out(points.size(), 0);
  if (distance) distance->assign(points.size(), 0.0f);
  for (std::size_t i = 0; i < points.size(); ++i) {
    float best = 3.4e38f;
    for (const World& w : world) {
      const glm::vec3 ap = points[i] - w.a;
      const float t = std::clamp(glm::dot(ap, w.ab) * w.inv_len2, 0.0f, 1.0f);
      const float d = std::abs(glm::length(ap - t * w.ab) - w.radius);
      if (d < best) best = d, out[i] = w.link;
    }
    if (distance) (*distance)[i] = best;
  }
  return out;
}

std::vector<PointCloud> ArticulatedBody::LinkModels(const PointCloud& cloud, std::span<const glm::dmat4> model, double max_distance) const {
  std::vector<float> distance;
  const std::vector<int> segment = Segment(cloud.positions, model, &distance);
  std::vector<PointCloud> out(links_.size());
  std::vector<glm::dmat4> to_link(links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) to_link[l] = glm::inverse(model[static_cast<std::size_t>(links_[l].joint)]);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (distance[i] > max_distance) continue;
    const std::size_t l = static_cast<std::size_t>(segment[i]);
    PointCloud& m = out[l];
    m.positions.emplace_back(glm::dvec3(to_link[l] * glm::dvec4(glm::dvec3(cloud.positions[i]), 1.0)));
    m.normals.emplace_back(glm::normalize(glm::dvec3(to_link[l] * glm::dvec4(glm::dvec3(cloud.normals[i]), 0.0))));
    m.colors.push_back(cloud.has_colors() ? cloud.colors[i] : Rgb{128, 128, 128});
  }
  return out;
}

}  // namespace wavanim::capture

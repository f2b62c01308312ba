// The articulated body of a skeleton as the capture module sees it: rigid
// links of capsules around the bones (seed 000's cylinder links). A link is
// carried by one joint with rotation channels; a joint without them (CMU's
// hip and clavicle bases) adds its bones to its nearest rotating ancestor's
// link, since nothing could move it alone. The same body gives the
// synthetic clouds their surface (cloud_synthesis.h) and the tracker its
// segmentation (articulated_icp.h).
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "wavanim/capture/point_cloud.h"
#include "wavanim/runtime/skeleton.h"

namespace wavanim::capture {

struct Capsule {
  glm::dvec3 a{0.0}, b{0.0};  // axis ends in the carrying joint's frame (metres)
  double radius = 0.0;
  Rgb colour{200, 200, 200};  // base colour of the synthetic texture
};

struct BodyLink {
  int joint = 0;        // the carrying joint
  int parent = -1;      // link index; -1 for the root link
  std::vector<int> children;
  std::vector<Capsule> capsules;
  std::string name;     // the joint's name
};

struct BodyOptions {
  // Bones shorter than this fraction of the body height get no capsule
  // (finger and toe stubs, zero offsets).
  double min_bone_fraction = 0.03;
};

class ArticulatedBody {
 public:
  // Throws wavanim::Error when no bone is long enough for a capsule.
  static ArticulatedBody FromSkeleton(const Skeleton& skeleton, const BodyOptions& options = {});

  const std::vector<BodyLink>& links() const { return links_; }  // parents before children
  // The link whose motion moves joint j (its own or its nearest ancestor's).
  int link_of_joint(int j) const { return link_of_joint_[static_cast<std::size_t>(j)]; }
  int joint_count() const { return static_cast<int>(link_of_joint_.size()); }
  double height() const { return height_; }  // the rest pose's largest extent (m)

  // Distance from `p` (world) to the surface of link l's capsules, negative
  // inside, given the carrying joints' model matrices.
  double SurfaceDistance(int l, const glm::dvec3& p, std::span<const glm::dmat4> model) const;
  // The link whose surface is nearest to each point (segmentation), and,
  // when `distance` is given, the distance to that surface.
  std::vector<int> Segment(std::span<const glm::vec3> points, std::span<const glm::dmat4> model, std::vector<float>* distance = nullptr) const;
  // A cloud split among the links at a pose: each link's points (within
  // `max_distance` of its surface; the rest is not the subject) in its
  // joint's frame, with normals (the cloud needs them) and colours (grey
  // without). The tracker's model and the stream's.
  std::vector<PointCloud> LinkModels(const PointCloud& cloud, std::span<const glm::dmat4> model, double max_distance) const;

 private:
  std::vector<BodyLink> links_;
  std::vector<int> link_of_joint_;
  double height_ = 1.0;
};

// Distance from p to the segment a-b.
double SegmentDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b);

}  // namespace wavanim::capture

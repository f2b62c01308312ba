// ARTICP (seed 000 §3): an articulated skeleton tracked through a stream of
// point clouds. The first cloud is segmented into the body's links at a
// given first pose, and each link keeps its points in its joint's frame
// (the model). Every later cloud is clustered into an (n,c)-clustered k-d
// tree, then each link is fitted by ICP from the root outward, its motion
// passed to the links below it; a link other than the root only rotates
// about its joint, which stays where its parent put it (the articulation
// constraint: the centroids of the cross-covariance are the joint). A
// global check then segments the cloud among the links and compares each
// link's second moment with its model's; links off by more than the
// threshold are fitted again against the points no well-fitted link
// claims, kept where that lowers their error.
//
// Before the links, the whole body is fitted as one rigid ICP; a link's ICP
// may also fit the links below it and take correspondences both ways
// (TrackerOptions; docs/capture.md#tracking says what each measured).
//
// Streaming: Track() takes one cloud at a time (it allocates per frame: an
// offline and editor-side tracker, not a game's per-frame path).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include "wavanim/capture/articulated_body.h"
#include "wavanim/capture/clustered_kd_tree.h"
#include "wavanim/capture/point_cloud.h"
#include "wavanim/capture/point_kd_tree.h"
#include "wavanim/runtime/clip.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/transform.h"

namespace wavanim::capture {

enum class TrackingMethod {
  kArticulated,  // ARTICP (the default)
  kRigid,        // the whole body as one rigid ICP: the baseline
};

enum class IcpObjective {
  kPointToPoint,  // the paper's (Besl-McKay): Kabsch on the correspondences
  kPointToPlane,  // distances along the cloud's normals, a little point-to-point
};

struct TrackerOptions {
  TrackingMethod method = TrackingMethod::kArticulated;
  IcpObjective objective = IcpObjective::kPointToPlane;
  bool global_fit = true;             // the second-moment check and re-fit
  int iterations = 4;                 // ICP iterations per link per pass, at most
  int model_points_per_link = 150;    // model points a link's ICP uses, at most
  double max_distance = 0.10;         // correspondences farther than this (m) are ignored
  double global_threshold = 0.7;      // link error (see docs/capture.md) above which it is re-fitted
  int global_passes = 2;
  // Before the links, the whole body is fitted as one rigid ICP on a sample
  // of this many model points (0: off), so the root does not slide on its
  // own few points.
  int body_points = 300;
  // A link's ICP also fits a sample of the links below it (rotating them
  // with it), so a fast limb moves as a whole before its parts are refined.
  bool fit_subtree = true;
  // Correspondences both ways: besides each model point's nearest cloud
  // point, each cloud point segmented to the link (at the pose after the
  // body fit) pulls its nearest model point. The cloud has only what the
  // cameras see now, so this side is blind to model points gone out of view.
  bool symmetric = true;
  ClusteringOptions clustering;
};

struct TrackingStats {
  double milliseconds = 0.0;  // wall time of the frame
  int refitted_links = 0;     // by the global check
  int iterations = 0;         // link ICP iterations, all links together
  double mean_distance = 0.0; // of the model points to their correspondences (m)
};

class ArticulatedTracker {
 public:
  // `first_pose`: the local transforms of every joint at the first cloud.
  // Throws wavanim::Error when the first cloud has no normals or fewer
  // points than links.
  ArticulatedTracker(const Skeleton& skeleton, const ArticulatedBody& body, std::span<const TransformT<double>> first_pose,
                     const PointCloud& first_cloud, const TrackerOptions& options = {});
  ~ArticulatedTracker();

  void Track(const PointCloud& cloud);

  // The current estimate: model matrices and local transforms of every joint.
  std::span<const glm::dmat4> model() const { return model_; }
  void LocalPose(std::span<TransformT<double>> out) const;
  const TrackingStats& stats() const { return stats_; }
  // The model points of link l in its joint's frame (all of them, not only
  // the subset the ICP uses): what the stream coder resamples.
  const PointCloud& link_model(int l) const { return link_models_[static_cast<std::size_t>(l)]; }
  const ArticulatedBody& body() const { return body_; }

 private:
  struct Scratch;
  void FitLinks(std::span<const int> links, const ClusteredKdTree& tree);
  double FitLink(int l, const ClusteredKdTree& tree);  // returns the mean correspondence distance
  void FitBody(const ClusteredKdTree& tree);
  void Apply(int l, const glm::dmat4& delta);
  std::vector<double> LinkErrors(const PointCloud& cloud, std::vector<int>* segment) const;

  const Skeleton& skeleton_;
  const ArticulatedBody& body_;
  TrackerOptions options_;
  std::vector<glm::dmat4> model_;
  PointCloud body_model_;                   // the body_points sample, in the root link's frame
  std::vector<std::vector<int>> subtree_;  // per link: the joints it moves
  std::vector<PointCloud> link_models_;    // per link, in its joint's frame
  std::vector<std::vector<std::uint32_t>> icp_subset_;  // per link: a sample of its own model points
  struct FitPoint {
    int link;
    std::uint32_t index;
  };
  std::vector<std::vector<FitPoint>> fit_points_;  // per link: the model points its ICP fits
  std::vector<std::vector<int>> links_below_;       // per link: itself and every link below it
  std::vector<PointKdTree> link_model_trees_;      // per link, over its model points (link frame)
  std::vector<std::vector<std::uint32_t>> cloud_of_link_;  // this frame: cloud points segmented to each link
  std::vector<int> order_;                 // links root first (breadth first)
  const PointCloud* cloud_ = nullptr;
  TrackingStats stats_;
  std::unique_ptr<Scratch> scratch_;
};

// A whole sequence already in memory, tracked from `first_pose` at clouds[0]:
// the motion as a clip of `skeleton` at `rate` (one frame per cloud), the
// tracker's link models, and the summed cost of Track() (clouds 1 onward).
struct TrackedSequence {
  Clip motion;
  std::vector<PointCloud> link_models;
  double milliseconds = 0.0;
};
TrackedSequence TrackSequence(std::shared_ptr<const Skeleton> skeleton, const ArticulatedBody& body, std::span<const TransformT<double>> first_pose,
                              std::span<const PointCloud> clouds, double rate, const TrackerOptions& options = {});

// The first pose without one given: the skeleton's rest pose moved onto the
// cloud (centroid, the best of 12 headings), then its capsules fitted to
// the cloud by articulated ICP (cloud points to their link's capsule
// surface) — for a subject that starts near the skeleton's rest pose.
std::vector<TransformT<double>> FitFirstPose(const Skeleton& skeleton, const ArticulatedBody& body, const PointCloud& cloud, int iterations = 30);

}  // namespace wavanim::capture

#include "wavanim/capture/articulated_icp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "wavanim/base/error.h"
#include "wavanim/bake/pose_clip_writer.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim::capture {

namespace {

Eigen::Vector3d E(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// Sums for the best rigid motion taking points x onto points q.
// Also, for the point-to-plane objective, the normal equations of the
// motion linearised about `pivot`: a rotation vector w about the pivot and
// a translation t, residual (x - q).n + w.(d x n) + t.n with d = x - pivot,
// plus kPointWeight of the point-to-point residual (x - q) + w x d + t, which
// keeps directions the planes leave free (sliding along a limb) in place.
constexpr double kPointWeight = 0.05;
struct PairSums {
  explicit PairSums(const glm::dvec3& p) : pivot(E(p)) {}
  Eigen::Vector3d pivot;
  Eigen::Vector3d sx = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sxq = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  int n = 0;  // correspondences added
  double distance = 0.0;
  void Add(const glm::dvec3& x, const glm::dvec3& q, const glm::dvec3& normal) {
    const Eigen::Vector3d ex = E(x), eq = E(q), nn = E(normal), d = ex - pivot, e = ex - eq;
    sx += ex, sq += eq, sxq += ex * eq.transpose();
    Eigen::Matrix<double, 6, 1> j;
    j << d.cross(nn), nn;
    a += j * j.transpose();
    b -= j * e.dot(nn);
    const Eigen::Matrix3d cross = (Eigen::Matrix3d() << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0).finished();
    a.topLeftCorner<3, 3>() += kPointWeight * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    a.topRightCorner<3, 3>() += kPointWeight * cross;
    a.bottomLeftCorner<3, 3>() -= kPointWeight * cross;
    a.bottomRightCorner<3, 3>() += kPointWeight * Eigen::Matrix3d::Identity();
    b.head<3>() -= kPointWeight * d.cross(e);
    b.tail<3>() -= kPointWeight * e;
    ++n;
    distance += glm::length(q - x);
  }
};

// The point-to-plane step: rotation about the pivot (and, unless
// constrained, a translation) solving the linearised normal equations.
glm::dmat4 PlaneFit(const PairSums& s, bool constrained) {
  Eigen::Vector3d w, t = Eigen::Vector3d::Zero();
  if (constrained) {
    w = (s.a.topLeftCorner<3, 3>() + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(s.b.head<3>());
  } else {
    const Eigen::Matrix<double, 6, 1> x = (s.a + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(s.b);
    w = x.head<3>(), t = x.tail<3>();
  }
  const double angle = w.norm();
  const glm::dquat r = angle > 1e-12 ? glm::angleAxis(angle, glm::dvec3(w.x() / angle, w.y() / angle, w.z() / angle)) : glm::dquat(1, 0, 0, 0);
  const glm::dvec3 p(s.pivot.x(), s.pivot.y(), s.pivot.z());
  glm::dmat4 m = glm::mat4_cast(r);
  m[3] = glm::dvec4(p - glm::dvec3(m * glm::dvec4(p, 0.0)) + glm::dvec3(t.x(), t.y(), t.z()), 1.0);
  return m;
}

// Kabsch: the rotation R minimising sum |R a_i - b_i|^2 from H = sum a b^T.
Eigen::Matrix3d Rotation(const Eigen::Matrix3d& h) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * d * svd.matrixU().transpose();
}

// The rigid motion (world) best taking x onto q: about `pivot` when given
// (the articulation constraint: the pivot is the joint and stays fixed),
// else the full motion about the centroids.
glm::dmat4 RigidFit(const PairSums& s, const glm::dvec3* pivot) {
  Eigen::Vector3d cx, cq;
  if (pivot) cx = cq = E(*pivot);
  else cx = s.sx / s.n, cq = s.sq / s.n;
  // sum (x - cx)(q - cq)^T expanded from the sums.
  const Eigen::Matrix3d h = s.sxq - cx * s.sq.transpose() - s.sx * cq.transpose() + s.n * cx * cq.transpose();
  const Eigen::Matrix3d r = Rotation(h);
  const Eigen::Vector3d t = cq - r * cx;
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c) {
    for (int row = 0; row < 3; ++row) m[c][row] = r(row, c);
    m[3][c] = t(c);
  }
  return m;
}

double DeltaSize(const glm::dmat4& d, double reach) {
  const double trace = d[0][0] + d[1][1] + d[2][2];
  const double angle = std::acos(std::clamp(0.5 * (trace - 1.0), -1.0, 1.0));
  return angle * reach + glm::length(glm::dvec3(d[3]));
}

std::vector<glm::dmat4> ModelFromLocal(const Skeleton& s, std::span<const TransformT<double>> local) {
  std::vector<glm::dmat4> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModel<double>(s, local, model);
  return model;
}

// Per link: the joints its motion moves (those whose link is it or below it).
std::vector<std::vector<int>> Subtrees(const ArticulatedBody& body) {
  std::vector<std::vector<int>> out(body.links().size());
  for (int j = 0; j < body.joint_count(); ++j)
    for (int l = body.link_of_joint(j); l >= 0; l = body.links()[static_cast<std::size_t>(l)].parent) out[static_cast<std::size_t>(l)].push_back(j);
  return out;
}

std::vector<int> BreadthFirst(const ArticulatedBody& body) {
  std::vector<int> order;
  for (std::size_t l = 0; l < body.links().size(); ++l)
    if (body.links()[l].parent < 0) order.push_back(static_cast<int>(l));
  for (std::size_t i = 0; i < order.size(); ++i)
    for (const int c : body.links()[static_cast<std::size_t>(order[i])].children) order.push_back(c);
  return order;
}

void ApplyToJoints(std::vector<glm::dmat4>* model, std::span<const int> joints, const glm::dmat4& delta) {
  for (const int j : joints) (*model)[static_cast<std::size_t>(j)] = delta * (*model)[static_cast<std::size_t>(j)];
}

void LocalFromModel(const Skeleton& s, std::span<const glm::dmat4> model, std::span<TransformT<double>> out) {
  for (int j = 0; j < s.joint_count(); ++j) {
    const glm::dmat4 local = s.joints[j].parent < 0 ? model[j] : glm::inverse(model[s.joints[j].parent]) * model[j];
    glm::dmat3 r(local);
    for (int c = 0; c < 3; ++c) r[c] = glm::normalize(r[c]);
    out[j].translation = glm::dvec3(local[3]);
    out[j].rotation = glm::normalize(glm::quat_cast(r));
    out[j].scale = glm::dvec3(s.joints[j].rest.scale);
  }
}

glm::dvec3 Position(const glm::dmat4& m) { return glm::dvec3(m[3]); }

}  // namespace

struct ArticulatedTracker::Scratch {
  ClusteredKdTree tree, remainder_tree;
  std::vector<int> segment;
  std::vector<float> distance;
  std::vector<std::uint8_t> keep;
};

ArticulatedTracker::ArticulatedTracker(const Skeleton& skeleton, const ArticulatedBody& body, std::span<const TransformT<double>> first_pose,
                                       const PointCloud& first_cloud, const TrackerOptions& options)
    : skeleton_(skeleton), body_(body), options_(options), scratch_(std::make_unique<Scratch>()) {
  if (!first_cloud.has_normals()) throw Error("the first cloud has no normals (estimate them first)");
  if (first_cloud.size() < body.links().size()) throw Error("the first cloud has fewer points than the body has links");
  model_ = ModelFromLocal(skeleton, first_pose);
  link_models_ = body.LinkModels(first_cloud, model_, options.max_distance);
  const std::size_t links = body.links().size();
  subtree_ = Subtrees(body);
  order_ = BreadthFirst(body);
  if (options.method == TrackingMethod::kRigid) {
    // One link: every model point in the root link's frame, moving every joint.
    const int root = order_[0];
    const glm::dmat4 to_root = glm::inverse(model_[static_cast<std::size_t>(body.links()[static_cast<std::size_t>(root)].joint)]);
    PointCloud all;
    for (std::size_t l = 0; l < links; ++l) {
      const glm::dmat4 m = to_root * model_[static_cast<std::size_t>(body.links()[l].joint)];
      for (std::size_t i = 0; i < link_models_[l].size(); ++i) {
        all.positions.emplace_back(glm::dvec3(m * glm::dvec4(glm::dvec3(link_models_[l].positions[i]), 1.0)));
        all.normals.emplace_back(glm::dvec3(m * glm::dvec4(glm::dvec3(link_models_[l].normals[i]), 0.0)));
        all.colors.push_back(link_models_[l].colors[i]);
      }
    }
    link_models_[static_cast<std::size_t>(root)] = std::move(all);
    for (std::size_t l = 0; l < links; ++l)
      if (static_cast<int>(l) != root) link_models_[l] = PointCloud{};
    subtree_[static_cast<std::size_t>(root)].clear();
    for (int j = 0; j < skeleton.joint_count(); ++j) subtree_[static_cast<std::size_t>(root)].push_back(j);
    order_ = {root};
    options_.global_fit = false;
  }
  icp_subset_.assign(links, {});
  const int per_link = options.method == TrackingMethod::kRigid ? options.model_points_per_link * static_cast<int>(links) : options.model_points_per_link;
  for (std::size_t l = 0; l < links; ++l) {
    const std::size_t n = link_models_[l].size();
    const std::size_t want = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(per_link, 3)));
    for (std::size_t k = 0; k < want; ++k) icp_subset_[l].push_back(static_cast<std::uint32_t>(k * n / want));  // evenly through the model
  }
  // What each link's ICP fits: its own sample, then (options_.fit_subtree)
  // an even sample of the links below it, which move with it.
  fit_points_.assign(links, {});
  for (const int l : order_) {
    std::vector<FitPoint>& out = fit_points_[static_cast<std::size_t>(l)];
    for (const std::uint32_t i : icp_subset_[static_cast<std::size_t>(l)]) out.push_back({l, i});
    if (!options_.fit_subtree || body.links()[static_cast<std::size_t>(l)].parent < 0) continue;  // the root: the body fit does it
    std::vector<FitPoint> below;
    std::vector<int> stack(body.links()[static_cast<std::size_t>(l)].children);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      for (const std::uint32_t i : icp_subset_[static_cast<std::size_t>(c)]) below.push_back({c, i});
      for (const int g : body.links()[static_cast<std::size_t>(c)].children) stack.push_back(g);
    }
    const std::size_t want = std::min<std::size_t>(below.size(), static_cast<std::size_t>(options_.model_points_per_link));
    for (std::size_t k = 0; k < want; ++k) out.push_back(below[k * below.size() / want]);
  }
  links_below_.assign(links, {});
  for (std::size_t l = 0; l < links; ++l)
    for (int k = static_cast<int>(l); k >= 0; k = body.links()[static_cast<std::size_t>(k)].parent) links_below_[static_cast<std::size_t>(k)].push_back(static_cast<int>(l));
  link_model_trees_.resize(links);
  for (std::size_t l = 0; l < links; ++l) link_model_trees_[l].Build(link_models_[l].positions);
  cloud_of_link_.assign(links, {});
  // The whole-body sample for the rigid start, in the root link's frame.
  std::size_t total = 0;
  for (const PointCloud& m : link_models_) total += m.size();
  const int root = order_[0];
  const glm::dmat4 to_root = glm::inverse(model_[static_cast<std::size_t>(body.links()[static_cast<std::size_t>(root)].joint)]);
  if (options_.method == TrackingMethod::kArticulated && options_.body_points > 0 && total > 0) {
    const std::size_t want = std::min<std::size_t>(total, static_cast<std::size_t>(options_.body_points));
    std::size_t next = 0, seen = 0;
    for (std::size_t l = 0; l < links; ++l) {
      const glm::dmat4 m = to_root * model_[static_cast<std::size_t>(body.links()[l].joint)];
      for (std::size_t i = 0; i < link_models_[l].size(); ++i, ++seen) {
        if (seen != next * total / want) continue;
        ++next;
        body_model_.positions.emplace_back(glm::dvec3(m * glm::dvec4(glm::dvec3(link_models_[l].positions[i]), 1.0)));
        body_model_.normals.emplace_back(glm::dvec3(m * glm::dvec4(glm::dvec3(link_models_[l].normals[i]), 0.0)));
        body_model_.colors.push_back(link_models_[l].colors[i]);
      }
    }
  }
}

void ArticulatedTracker::FitBody(const ClusteredKdTree& tree) {
  if (body_model_.size() < 3) return;
  const int root = order_[0];
  const int joint = body_.links()[static_cast<std::size_t>(root)].joint;
  const float max_d2 = static_cast<float>(options_.max_distance * options_.max_distance);
  for (int it = 0; it < options_.iterations; ++it) {
    const glm::dmat4& m = model_[static_cast<std::size_t>(joint)];
    PairSums sums(Position(m));
    for (std::size_t i = 0; i < body_model_.size(); ++i) {
      const glm::dvec3 x(m * glm::dvec4(glm::dvec3(body_model_.positions[i]), 1.0));
      const glm::vec3 nrm(glm::dvec3(m * glm::dvec4(glm::dvec3(body_model_.normals[i]), 0.0)));
      std::uint32_t k;
      float d2;
      if (tree.Nearest(glm::vec3(x), tree.ClusterOf(nrm, body_model_.colors[i]), max_d2, &k, &d2))
        sums.Add(x, glm::dvec3(cloud_->positions[k]), glm::dvec3(cloud_->normals[k]));
    }
    if (sums.n < 3) break;
    const glm::dmat4 delta = options_.objective == IcpObjective::kPointToPlane ? PlaneFit(sums, false) : RigidFit(sums, nullptr);
    for (glm::dmat4& x : model_) x = delta * x;
    if (DeltaSize(delta, body_.height()) < 2e-4) break;
  }
}

ArticulatedTracker::~ArticulatedTracker() = default;

void ArticulatedTracker::Apply(int l, const glm::dmat4& delta) { ApplyToJoints(&model_, subtree_[static_cast<std::size_t>(l)], delta); }

double ArticulatedTracker::FitLink(int l, const ClusteredKdTree& tree) {
  const std::vector<FitPoint>& points = fit_points_[static_cast<std::size_t>(l)];
  const BodyLink& link = body_.links()[static_cast<std::size_t>(l)];
  const bool constrained = options_.method == TrackingMethod::kArticulated && link.parent >= 0;
  const float max_d2 = static_cast<float>(options_.max_distance * options_.max_distance);
  double reach = 0.0;
  for (const Capsule& c : link.capsules) reach = std::max({reach, glm::length(c.a), glm::length(c.b)});
  if (options_.method == TrackingMethod::kRigid || link.parent < 0) reach = body_.height();
  double mean = 0.0;
  for (int it = 0; it < options_.iterations; ++it) {
    PairSums sums(Position(model_[static_cast<std::size_t>(link.joint)]));
    for (const FitPoint& f : points) {
      const PointCloud& p = link_models_[static_cast<std::size_t>(f.link)];
      const glm::dmat4& m = model_[static_cast<std::size_t>(body_.links()[static_cast<std::size_t>(f.link)].joint)];
      const glm::dvec3 x(m * glm::dvec4(glm::dvec3(p.positions[f.index]), 1.0));
      const glm::vec3 n(glm::dvec3(m * glm::dvec4(glm::dvec3(p.normals[f.index]), 0.0)));
      std::uint32_t k;
      float d2;
      if (!tree.Nearest(glm::vec3(x), tree.ClusterOf(n, p.colors[f.index]), max_d2, &k, &d2)) continue;
      sums.Add(x, glm::dvec3(cloud_->positions[k]), glm::dvec3(cloud_->normals[k]));
    }
    if (options_.symmetric) {
      // Cloud points of this link (and those below, when fitted with it) to
      // their nearest model point, an even sample of each link's.
      for (const int b : links_below_[static_cast<std::size_t>(l)]) {
        const std::vector<std::uint32_t>& mine = cloud_of_link_[static_cast<std::size_t>(b)];
        if (mine.empty() || (b != l && !options_.fit_subtree)) continue;
        const glm::dmat4& mb = model_[static_cast<std::size_t>(body_.links()[static_cast<std::size_t>(b)].joint)];
        const glm::dmat4 to_link = glm::inverse(mb);
        const std::size_t want = std::min<std::size_t>(mine.size(), static_cast<std::size_t>(b == l ? options_.model_points_per_link : options_.model_points_per_link / 4 + 1));
        for (std::size_t k = 0; k < want; ++k) {
          const glm::dvec3 q(cloud_->positions[mine[k * mine.size() / want]]);
          std::uint32_t i;
          float d2;
          if (!link_model_trees_[static_cast<std::size_t>(b)].Nearest(glm::vec3(glm::dvec3(to_link * glm::dvec4(q, 1.0))), &i, &d2, max_d2)) continue;
          const PointCloud& pb = link_models_[static_cast<std::size_t>(b)];
          sums.Add(glm::dvec3(mb * glm::dvec4(glm::dvec3(pb.positions[i]), 1.0)), q, glm::dvec3(mb * glm::dvec4(glm::dvec3(pb.normals[i]), 0.0)));
        }
      }
    }
    const glm::dmat4& m = model_[static_cast<std::size_t>(link.joint)];
    if (sums.n < 3) break;
    mean = sums.distance / sums.n;
    const glm::dvec3 pivot = Position(m);
    const glm::dmat4 delta = options_.objective == IcpObjective::kPointToPlane ? PlaneFit(sums, constrained) : RigidFit(sums, constrained ? &pivot : nullptr);
    Apply(l, delta);
    ++stats_.iterations;
    if (DeltaSize(delta, reach) < 2e-4) break;  // 0.2 mm at the link's reach
  }
  return mean;
}

void ArticulatedTracker::FitLinks(std::span<const int> links, const ClusteredKdTree& tree) {
  double total = 0.0;
  int fitted = 0;
  for (const int l : links) {
    if (fit_points_[static_cast<std::size_t>(l)].empty()) continue;
    total += FitLink(l, tree);
    ++fitted;
  }
  stats_.mean_distance = fitted ? total / fitted : 0.0;
}

std::vector<double> ArticulatedTracker::LinkErrors(const PointCloud& cloud, std::vector<int>* segment) const {
  // The paper's F_s: the cloud segmented among the links at the current pose;
  // each link's error compares the centroid and second moment of its model
  // points (posed) with those of the cloud points it got, relative to its size.
  std::vector<float>& distance = scratch_->distance;
  *segment = body_.Segment(cloud.positions, model_, &distance);
  const std::size_t links = body_.links().size();
  std::vector<Eigen::Vector3d> q_sum(links, Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> q_sq(links, Eigen::Matrix3d::Zero());
  std::vector<int> q_n(links, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const int l = (*segment)[i];
    const glm::dvec3 p(cloud.positions[i]);
    if (distance[i] > options_.max_distance) {
      (*segment)[i] = -1;  // claimed by no link
      continue;
    }
    q_sum[static_cast<std::size_t>(l)] += E(p), q_sq[static_cast<std::size_t>(l)] += E(p) * E(p).transpose(), ++q_n[static_cast<std::size_t>(l)];
  }
  std::vector<double> error(links, 0.0);
  for (std::size_t l = 0; l < links; ++l) {
    const PointCloud& p = link_models_[l];
    if (q_n[l] < 8 || p.size() < 8) continue;  // occluded: nothing to compare
    const glm::dmat4& m = model_[static_cast<std::size_t>(body_.links()[l].joint)];
    Eigen::Vector3d p_sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d p_sq = Eigen::Matrix3d::Zero();
    for (const glm::vec3& x : p.positions) {
      const Eigen::Vector3d w = E(glm::dvec3(m * glm::dvec4(glm::dvec3(x), 1.0)));
      p_sum += w, p_sq += w * w.transpose();
    }
    const Eigen::Vector3d mp = p_sum / static_cast<double>(p.size()), mq = q_sum[l] / q_n[l];
    const Eigen::Matrix3d cp = p_sq / static_cast<double>(p.size()) - mp * mp.transpose(), cq = q_sq[l] / q_n[l] - mq * mq.transpose();
    const double size2 = std::max(cp.trace(), 1e-4);
    error[l] = (mp - mq).norm() / std::sqrt(size2) + (cp - cq).norm() / size2;
  }
  return error;
}

void ArticulatedTracker::Track(const PointCloud& cloud) {
  const auto start = std::chrono::steady_clock::now();
  if (!cloud.has_normals()) throw Error("a cloud has no normals (estimate them first)");
  cloud_ = &cloud;
  stats_.refitted_links = 0;
  stats_.iterations = 0;
  scratch_->tree.Build(cloud, options_.clustering);
  FitBody(scratch_->tree);
  if (options_.symmetric) {
    const std::vector<int> segment = body_.Segment(cloud.positions, model_, &scratch_->distance);
    for (auto& list : cloud_of_link_) list.clear();
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (scratch_->distance[i] <= options_.max_distance) cloud_of_link_[static_cast<std::size_t>(segment[i])].push_back(static_cast<std::uint32_t>(i));
  }
  FitLinks(order_, scratch_->tree);
  if (options_.global_fit) {
    std::vector<double> error = LinkErrors(cloud, &scratch_->segment);
    for (int pass = 0; pass < options_.global_passes; ++pass) {
      std::vector<int> bad;
      double before = 0.0;
      for (const int l : order_)
        if (error[static_cast<std::size_t>(l)] > options_.global_threshold) bad.push_back(l), before += error[static_cast<std::size_t>(l)];
      if (bad.empty()) break;
      // Q-: the points of the badly fitted links and those no link claims.
      scratch_->keep.assign(cloud.size(), 0);
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        const int l = scratch_->segment[i];
        scratch_->keep[i] = l < 0 || error[static_cast<std::size_t>(l)] > options_.global_threshold;
      }
      scratch_->remainder_tree.Build(cloud, options_.clustering, scratch_->keep);
      const std::vector<glm::dmat4> saved = model_;
      FitLinks(bad, scratch_->remainder_tree);
      std::vector<int> segment;
      const std::vector<double> after = LinkErrors(cloud, &segment);
      double now = 0.0;
      for (const int l : bad) now += after[static_cast<std::size_t>(l)];
      if (now >= before) {
        model_ = saved;  // no improvement: stop
        break;
      }
      stats_.refitted_links += static_cast<int>(bad.size());
      error = after;
      scratch_->segment = std::move(segment);
    }
  }
  cloud_ = nullptr;
  stats_.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void ArticulatedTracker::LocalPose(std::span<TransformT<double>> out) const { LocalFromModel(skeleton_, model_, out); }

TrackedSequence TrackSequence(std::shared_ptr<const Skeleton> skeleton, const ArticulatedBody& body, std::span<const TransformT<double>> first_pose,
                              std::span<const PointCloud> clouds, double rate, const TrackerOptions& options) {
  if (clouds.empty()) throw Error("no clouds to track");
  ArticulatedTracker tracker(*skeleton, body, first_pose, clouds[0], options);
  TrackedSequence out;
  out.motion.skeleton = skeleton;
  out.motion.sample_rate = rate;
  out.motion.Allocate(static_cast<int>(clouds.size()));
  PoseClipWriter writer(&out.motion);
  std::vector<TransformT<double>> pose(first_pose.size());
  tracker.LocalPose(pose);
  writer.Store(0, pose);
  for (std::size_t f = 1; f < clouds.size(); ++f) {
    tracker.Track(clouds[f]);
    out.milliseconds += tracker.stats().milliseconds;
    tracker.LocalPose(pose);
    writer.Store(static_cast<int>(f), pose);
  }
  for (std::size_t l = 0; l < body.links().size(); ++l) out.link_models.push_back(tracker.link_model(static_cast<int>(l)));
  return out;
}

std::vector<TransformT<double>> FitFirstPose(const Skeleton& skeleton, const ArticulatedBody& body, const PointCloud& cloud, int iterations) {
  std::vector<TransformT<double>> local(static_cast<std::size_t>(skeleton.joint_count()));
  RestLocalPose<double>(skeleton, local);
  if (cloud.size() == 0) return local;
  glm::dvec3 centroid(0.0);
  for (const glm::vec3& p : cloud.positions) centroid += glm::dvec3(p);
  centroid /= static_cast<double>(cloud.size());
  auto score = [&](const std::vector<glm::dmat4>& model) {
    double sum = 0.0;
    const std::size_t step = std::max<std::size_t>(1, cloud.size() / 500);
    for (std::size_t i = 0; i < cloud.size(); i += step) {
      double best = 1e30;
      for (std::size_t l = 0; l < body.links().size(); ++l)
        best = std::min(best, std::abs(body.SurfaceDistance(static_cast<int>(l), glm::dvec3(cloud.positions[i]), model)));
      sum += best;
    }
    return sum;
  };
  // Heading and placement: the rest pose's joint centroid on the cloud's.
  const TransformT<double> rest_root = local[0];
  double best_score = 1e300;
  TransformT<double> best_root = rest_root;
  for (int h = 0; h < 12; ++h) {
    local[0] = rest_root;
    local[0].rotation = glm::angleAxis(2.0 * std::numbers::pi * h / 12.0, glm::dvec3(0, 1, 0)) * rest_root.rotation;
    std::vector<glm::dmat4> model = ModelFromLocal(skeleton, local);
    glm::dvec3 joints(0.0);
    for (const glm::dmat4& m : model) joints += Position(m);
    joints /= static_cast<double>(model.size());
    local[0].translation += centroid - joints;
    model = ModelFromLocal(skeleton, local);
    if (const double s = score(model); s < best_score) best_score = s, best_root = local[0];
  }
  local[0] = best_root;
  std::vector<glm::dmat4> model = ModelFromLocal(skeleton, local);
  const std::vector<std::vector<int>> subtree = Subtrees(body);
  const std::vector<int> order = BreadthFirst(body);
  for (int it = 0; it < iterations; ++it) {
    const std::vector<int> segment = body.Segment(cloud.positions, model);
    for (const int l : order) {
      const BodyLink& link = body.links()[static_cast<std::size_t>(l)];
      const glm::dmat4& m = model[static_cast<std::size_t>(link.joint)];
      PairSums sums(Position(m));
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (segment[i] != l) continue;
        const glm::dvec3 q(cloud.positions[i]);
        // The nearest point of the link's capsule surfaces to q.
        double best = 1e30;
        glm::dvec3 s(0.0);
        for (const Capsule& c : link.capsules) {
          const glm::dvec3 a(m * glm::dvec4(c.a, 1.0)), b(m * glm::dvec4(c.b, 1.0));
          const glm::dvec3 ab = b - a;
          const double t = glm::dot(ab, ab) > 0 ? std::clamp(glm::dot(q - a, ab) / glm::dot(ab, ab), 0.0, 1.0) : 0.0;
          const glm::dvec3 axis = a + t * ab, radial = q - axis;
          const double r = glm::length(radial);
          const double d = std::abs(r - c.radius);
          if (d < best) best = d, s = axis + (r > 1e-9 ? c.radius / r : 0.0) * radial;
        }
        if (best < 0.25) sums.Add(s, q, glm::dvec3(0.0));
      }
      if (sums.n < 3) continue;
      const glm::dvec3 pivot = Position(m);
      ApplyToJoints(&model, subtree[static_cast<std::size_t>(l)], RigidFit(sums, link.parent >= 0 ? &pivot : nullptr));
    }
  }
  LocalFromModel(skeleton, model, local);
  return local;
}

}  // namespace wavanim::capture

#include "prior_rig_solve.h"

#include <Eigen/Dense>

#include "wavanim/bake/retarget.h"
#include "wavanim/base/error.h"
#include "wavanim/ik/solver_skeleton.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim::cli {

namespace {

Clip OneFrame(std::shared_ptr<const Skeleton> skeleton, std::span<const float> values) {
  Clip clip;
  clip.skeleton = std::move(skeleton);
  clip.sample_rate = 30.0;
  clip.Allocate(1);
  for (int c = 0; c < clip.channel_count(); ++c) clip.channel(c)[0] = values[static_cast<std::size_t>(c)];
  return clip;
}

std::vector<glm::dvec3> Positions(const Skeleton& s, std::span<const float> values) {
  std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count()));
  ComputeLocalPose<double>(s, values.data(), 1, local);
  std::vector<glm::dmat4> model(local.size());
  LocalToModel<double>(s, local, model);
  std::vector<glm::dvec3> out;
  for (const glm::dmat4& m : model) out.emplace_back(m[3]);
  return out;
}

// The similarity x -> scale * R x + t that best maps points a onto b (Umeyama).
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  glm::dvec3 operator()(const glm::dvec3& x) const {
    const Eigen::Vector3d y = scale * rotation * Eigen::Vector3d(x.x, x.y, x.z) + translation;
    return {y.x(), y.y(), y.z()};
  }
};

Similarity FitSimilarity(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  const double n = static_cast<double>(a.size());
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) ma += Eigen::Vector3d(a[i].x, a[i].y, a[i].z) / n, mb += Eigen::Vector3d(b[i].x, b[i].y, b[i].z) / n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var_a = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d x = Eigen::Vector3d(a[i].x, a[i].y, a[i].z) - ma, y = Eigen::Vector3d(b[i].x, b[i].y, b[i].z) - mb;
    cov += y * x.transpose() / n;
    var_a += x.squaredNorm() / n;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;  // no reflection
  Similarity s;
  s.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  s.scale = var_a > 0 ? (svd.singularValues().asDiagonal() * d).trace() / var_a : 1.0;
  s.translation = mb - s.scale * s.rotation * ma;
  return s;
}

}  // namespace

PriorRigSolve SolveThroughPriorSkeleton(std::shared_ptr<const Skeleton> rig, std::span<const float> current,
                                        const std::vector<Constraint>& constraints, std::shared_ptr<const PriorAsset> prior,
                                        const PoserOptions& options, int starts,
                                        const std::vector<std::pair<std::string, std::string>>& pairs) {
  auto prior_skeleton = std::make_shared<Skeleton>();
  if (!PriorSkeleton(*prior, prior_skeleton.get()))
    throw Error("the prior is for another skeleton and holds none to retarget through (train it again with this version of train-prior)");
  std::vector<std::pair<std::string, std::string>> prior_rig;  // FindRetargetMap takes (target, source)
  for (const auto& [r, p] : pairs) prior_rig.emplace_back(p, r);
  const RetargetMap to_prior = FindRetargetMap(*rig, *prior_skeleton, prior_rig), to_rig = FindRetargetMap(*prior_skeleton, *rig, pairs);
  PriorRigSolve out;
  out.mapped_joints = to_rig.mapped;
  // The rig's pose on the prior's skeleton: the start, and the pairing of their spaces.
  const Clip start = RetargetClip(OneFrame(rig, current), prior_skeleton, to_prior);
  const std::vector<float> prior_start = start.FrameValues(0);
  const auto rig_positions = Positions(*rig, current), prior_positions = Positions(*prior_skeleton, prior_start);
  std::vector<int> prior_of_rig(static_cast<std::size_t>(rig->joint_count()), -1);
  std::vector<glm::dvec3> a, b;
  for (int p = 0; p < prior_skeleton->joint_count(); ++p) {
    const int r = to_prior.source_of[static_cast<std::size_t>(p)];
    if (r < 0) continue;
    prior_of_rig[static_cast<std::size_t>(r)] = p;
    a.push_back(rig_positions[static_cast<std::size_t>(r)]);
    b.push_back(prior_positions[static_cast<std::size_t>(p)]);
  }
  if (a.size() < 3) throw Error("the rig and the prior's skeleton pair fewer than three joints");
  const Similarity rig_to_prior = FitSimilarity(a, b);
  out.scale = rig_to_prior.scale;
  std::vector<Constraint> carried;
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const Constraint& c = constraints[i];
    if (!IsWorldPointTarget(c))
      throw Error("constraint " + std::to_string(i) + ": only 3D point and fixed constraints cross to the prior's skeleton");
    const int p = prior_of_rig[static_cast<std::size_t>(c.a.joint)];
    if (p < 0) throw Error("constraint " + std::to_string(i) + ": joint '" + rig->joints[c.a.joint].name + "' has no partner in the prior's skeleton");
    Constraint k = c;
    k.a.joint = p;
    k.a.offset = glm::dvec3(0.0);  // a point on the rig's bone has no place on the other skeleton's
    k.target = rig_to_prior(c.target);
    carried.push_back(k);
  }
  Poser on_prior(prior_skeleton, prior);
  on_prior.SetConstraints(carried);
  out.on_prior = on_prior.SolveCold(prior_start, options, starts);
  // Back onto the rig, then plain IK there for its own constraints (offsets and proportions included).
  const Clip back = RetargetClip(OneFrame(prior_skeleton, out.on_prior.values), rig, to_rig);
  const SolverSkeleton solver(*rig, back.FrameValues(0));
  Poser finish(solver.skeleton(), nullptr);
  finish.SetConstraints(constraints);
  PoserOptions ik = options;
  ik.weights.prior = 0.0;
  out.refined = finish.Solve(solver.current(), ik);
  out.values = solver.ToRig(out.refined.values);
  return out;
}

}  // namespace wavanim::cli

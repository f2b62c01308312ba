#include "prior_rig_solve.h"

#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "wavanim/bake/metrics.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/base/error.h"
#include "wavanim/ik/solver_skeleton.h"

namespace wavanim::cli {

Clip OneFrameClip(std::shared_ptr<const Skeleton> skeleton, std::span<const float> values) {
  Clip clip;
  clip.skeleton = std::move(skeleton);
  clip.sample_rate = 30.0;
  clip.Allocate(1);
  for (int c = 0; c < clip.channel_count(); ++c) clip.channel(c)[0] = values[static_cast<std::size_t>(c)];
  return clip;
}

namespace {

// The similarity (scale, rotation, offset) that best maps points a onto b: Umeyama's method, as Eigen has it.
Eigen::Matrix4d FitSimilarity(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(a.size())), to(3, static_cast<Eigen::Index>(b.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    from.col(static_cast<Eigen::Index>(i)) << a[i].x, a[i].y, a[i].z;
    to.col(static_cast<Eigen::Index>(i)) << b[i].x, b[i].y, b[i].z;
  }
  return Eigen::umeyama(from, to, true);
}

glm::dvec3 Apply(const Eigen::Matrix4d& m, const glm::dvec3& x) {
  const Eigen::Vector4d y = m * Eigen::Vector4d(x.x, x.y, x.z, 1.0);
  return {y.x(), y.y(), y.z()};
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
  const Clip start = RetargetClip(OneFrameClip(rig, current), prior_skeleton, to_prior);
  const std::vector<float> prior_start = start.FrameValues(0);
  const auto rig_positions = PoseJointPositions(*rig, current), prior_positions = PoseJointPositions(*prior_skeleton, prior_start);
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
  const Eigen::Matrix4d rig_to_prior = FitSimilarity(a, b);
  out.scale = std::cbrt(rig_to_prior.topLeftCorner<3, 3>().determinant());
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
    k.target = Apply(rig_to_prior, c.target);
    carried.push_back(k);
  }
  Poser on_prior(prior_skeleton, prior);
  on_prior.SetConstraints(carried);
  out.on_prior = on_prior.SolveCold(prior_start, options, starts);
  // Back onto the rig, then plain IK there for its own constraints (offsets and proportions included).
  const Clip back = RetargetClip(OneFrameClip(prior_skeleton, out.on_prior.values), rig, to_rig);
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

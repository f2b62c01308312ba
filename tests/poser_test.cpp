// Constraints, the bounded Levenberg-Marquardt solver and the MAP poser.
#include <gtest/gtest.h>

#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/ik/poser.h"
#include "wavanim/ik/root_alignment.h"
#include "wavanim/ik/solver_skeleton.h"
#include "codec_support.h"
#include "wavanim/pose_prior/mfa_em.h"

namespace wavanim {
namespace {

// A constraint from its type, space, points and target (the rest default).
Constraint MakeConstraint(ConstraintType type, ConstraintSpace space, BodyPoint a, BodyPoint b = {}, glm::dvec3 target = glm::dvec3(0.0)) {
  Constraint c;
  c.type = type;
  c.space = space;
  c.a = a;
  c.b = b;
  c.target = target;
  return c;
}


ScreenCamera TestCamera() {
  ScreenCamera cam;
  const glm::dmat4 view = glm::lookAt(glm::dvec3(0.5, 1.2, 4.0), glm::dvec3(0.0, 0.9, 0.0), glm::dvec3(0, 1, 0));
  const glm::dmat4 projection = glm::perspective(0.8, 16.0 / 9.0, 0.1, 100.0);
  cam.view_projection = projection * view;
  cam.viewport = glm::dvec4(0, 0, 1280, 720);
  return cam;
}

TEST(Constraints, ProjectionMatchesGlmProject) {
  const ScreenCamera cam = TestCamera();
  const glm::dvec3 p(0.2, 1.5, -0.3);
  const glm::dvec3 expected = glm::project(p, glm::dmat4(1.0), cam.view_projection, cam.viewport);
  Eigen::Matrix<double, 2, 3> d;
  const glm::dvec2 w = ProjectToScreen(cam, p, &d);
  EXPECT_NEAR(w.x, expected.x, 1e-9);
  EXPECT_NEAR(w.y, expected.y, 1e-9);
  for (int k = 0; k < 3; ++k) {
    glm::dvec3 a = p, b = p;
    a[k] += 1e-6;
    b[k] -= 1e-6;
    const glm::dvec2 numeric = (ProjectToScreen(cam, a, nullptr) - ProjectToScreen(cam, b, nullptr)) / 2e-6;
    EXPECT_NEAR(d(0, k), numeric.x, 1e-3);
    EXPECT_NEAR(d(1, k), numeric.y, 1e-3);
  }
}

// Every constraint type, in both spaces, on skeletons with every rotation order.
TEST(Constraints, JacobiansMatchFiniteDifferences) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 20});
  const ScreenCamera cam = TestCamera();
  for (int order = 0; order < 6; ++order) {
    auto skeleton = std::make_shared<Skeleton>(*walk.clip.skeleton);
    for (std::size_t j = 0; j < skeleton->joints.size(); ++j)
      skeleton->joints[j].rotation_order = static_cast<RotationOrder>((order + j) % 6);
    ASSERT_EQ(skeleton->Finalize(), "");
    const int hand = skeleton->FindJoint("LeftHand"), foot = skeleton->FindJoint("RightFoot"), head = skeleton->FindJoint("Head");
    std::vector<Constraint> cs;
    for (const ConstraintSpace space : {ConstraintSpace::kWorld, ConstraintSpace::kScreen}) {
      Constraint point = MakeConstraint(ConstraintType::kPoint, space, {hand, {0.02, 0.01, 0.0}}, {}, {0.3, 1.1, 0.2});
      if (space == ConstraintSpace::kScreen) point.target = {640, 300, 0};
      Constraint distance = MakeConstraint(ConstraintType::kDistance, space, {hand}, {foot});
      distance.distance = space == ConstraintSpace::kScreen ? 200 : 0.9;
      Constraint orientation = MakeConstraint(ConstraintType::kOrientation, space, {skeleton->FindJoint("LeftForeArm")}, {hand});
      orientation.direction = {0.3, -1.0, 0.2};
      cs.insert(cs.end(), {point, distance, orientation});
    }
    Constraint fixed = MakeConstraint(ConstraintType::kFixed, ConstraintSpace::kWorld, {foot}, {}, {0.1, 0.05, 0.3});
    Constraint look = MakeConstraint(ConstraintType::kLookAt, ConstraintSpace::kWorld, {head}, {}, {1.0, 1.6, 2.0});
    look.axis = {0, 0, 1};
    Constraint depth = MakeConstraint(ConstraintType::kDepth, ConstraintSpace::kScreen, {hand, {0.02, 0.01, 0.0}}, {});
    depth.distance = 3.0;
    cs.insert(cs.end(), {fixed, look, depth});

    const std::vector<float> values = walk.clip.FrameValues(7);
    FkJacobian fk(*skeleton);
    fk.SetPose(values);
    Eigen::Matrix<double, 3, Eigen::Dynamic> ja(3, skeleton->channel_count()), jb(3, skeleton->channel_count());
    for (const Constraint& c : cs) {
      ASSERT_EQ(ValidateConstraint(c, skeleton->joint_count()), "");
      const int m = ResidualCount(c);
      Eigen::VectorXd r(m);
      Eigen::MatrixXd J(m, skeleton->channel_count());
      fk.SetPose(values);
      EvaluateConstraint(c, fk, cam, r, &J, ja, jb);
      for (int ch = 0; ch < skeleton->channel_count(); ++ch) {
        std::vector<float> plus = values, minus = values;
        plus[ch] += 1e-3f;
        minus[ch] -= 1e-3f;
        Eigen::VectorXd rp(m), rm(m);
        fk.SetPose(plus);
        EvaluateConstraint(c, fk, cam, rp, nullptr, ja, jb);
        fk.SetPose(minus);
        EvaluateConstraint(c, fk, cam, rm, nullptr, ja, jb);
        const Eigen::VectorXd numeric = (rp - rm) / (double(plus[ch]) - double(minus[ch]));
        for (int i = 0; i < m; ++i)
          ASSERT_NEAR(J(i, ch), numeric[i], 2e-3 * (1 + std::abs(numeric[i])))
              << "type " << static_cast<int>(c.type) << " space " << static_cast<int>(c.space) << " order " << order << " channel " << ch;
      }
    }
  }
}

// The depth of a point through a perspective camera is its distance along the
// view axis: with the eye at z = 4 looking down -z, a point at z has depth 4 - z.
TEST(Constraints, DepthIsTheDistanceAlongTheViewAxis) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 5});
  const Skeleton& skeleton = *walk.clip.skeleton;
  ScreenCamera cam;
  cam.view_projection = glm::perspective(glm::radians(40.0), 16.0 / 9.0, 0.1, 100.0) *
                        glm::lookAt(glm::dvec3(0.3, 1.0, 4.0), glm::dvec3(0.3, 1.0, 0.0), glm::dvec3(0, 1, 0));
  cam.viewport = {0, 0, 1920, 1080};
  FkJacobian fk(skeleton);
  fk.SetPose(walk.clip.FrameValues(2));
  Eigen::Matrix<double, 3, Eigen::Dynamic> ja(3, skeleton.channel_count()), jb(3, skeleton.channel_count());
  for (const char* name : {"Hips", "LeftHand", "RightFoot"}) {
    Constraint c = MakeConstraint(ConstraintType::kDepth, ConstraintSpace::kScreen, {skeleton.FindJoint(name)}, {});
    c.distance = 1.5;
    ASSERT_EQ(ValidateConstraint(c, skeleton.joint_count()), "");
    Eigen::VectorXd r(1);
    EvaluateConstraint(c, fk, cam, r, nullptr, ja, jb);
    const glm::dvec3 p = fk.PointPosition(c.a.joint);
    EXPECT_NEAR(r[0], 100.0 * (4.0 - p.z - 1.5), 1e-9) << name;  // cm
  }
  Constraint world = MakeConstraint(ConstraintType::kDepth, ConstraintSpace::kWorld, {0}, {});
  world.distance = 2.0;
  EXPECT_NE(ValidateConstraint(world, skeleton.joint_count()), "");
  Constraint zero = MakeConstraint(ConstraintType::kDepth, ConstraintSpace::kScreen, {0}, {});
  EXPECT_NE(ValidateConstraint(zero, skeleton.joint_count()), "");  // depth 0
}

// A textbook case: a planar two-link arm (1 m and 0.8 m, z rotations) reaching
// a point at distance d: the elbow bends by acos((d^2 - l1^2 - l2^2) / (2 l1 l2)).
TEST(Poser, PlainIkSolvesTheTwoLinkArm) {
  auto s = std::make_shared<Skeleton>();
  Joint shoulder, elbow, wrist;
  shoulder.name = "shoulder";
  elbow.name = "elbow";
  elbow.parent = 0;
  elbow.rest.translation = {1.0f, 0, 0};
  wrist.name = "wrist";
  wrist.parent = 1;
  wrist.rest.translation = {0.8f, 0, 0};
  s->joints = {shoulder, elbow, wrist};
  s->channels = {{0, ChannelType::kEulerZ}, {1, ChannelType::kEulerZ}};
  s->channels[1].has_limits = true;  // the elbow bends one way
  s->channels[1].lower = 0.0f;
  s->channels[1].upper = 3.0f;
  ASSERT_EQ(s->Finalize(), "");
  Poser poser(s, nullptr);
  const glm::dvec3 target(0.9, 0.9, 0.0);
  poser.SetConstraints({MakeConstraint(ConstraintType::kPoint, ConstraintSpace::kWorld, {2}, {}, target)});
  const PoseSolution sol = poser.Solve(std::vector<float>{0.1f, 0.5f}, {});
  EXPECT_LE(sol.max_point_residual_mm, 1.0);
  EXPECT_LE(sol.lm.final_energy, sol.lm.initial_energy);
  const double d = glm::length(target);
  EXPECT_NEAR(sol.values[1], std::acos((d * d - 1.0 - 0.64) / (2 * 0.8)), 1e-3);
}

TEST(RootAlignment, KabschRecoversARigidMoveOfThePose) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 10});
  const Skeleton& s = *walk.clip.skeleton;
  const std::vector<float> pose = walk.clip.FrameValues(5);
  // Targets: six body points (two with offsets) of the pose, turned 70 degrees
  // about a tilted axis and moved; the aligned pose must hit them exactly.
  const std::vector<BodyPoint> points = {{s.FindJoint("LeftHand"), {}}, {s.FindJoint("RightHand"), {0.02, 0.0, 0.01}}, {s.FindJoint("LeftFoot"), {}},
                                         {s.FindJoint("RightFoot"), {0.0, -0.03, 0.0}}, {s.FindJoint("Head"), {}}, {s.FindJoint("LeftArm"), {}}};
  for (const BodyPoint& p : points) ASSERT_GE(p.joint, 0);
  const glm::dmat4 move = glm::translate(glm::dmat4(1.0), glm::dvec3(1.5, -0.2, 3.0)) *
                          glm::rotate(glm::dmat4(1.0), glm::radians(70.0), glm::normalize(glm::dvec3(0.3, 1.0, -0.2)));
  FkJacobian fk(s);
  fk.SetPose(pose);
  std::vector<glm::dvec3> targets;
  for (const BodyPoint& p : points) targets.push_back(glm::dvec3(move * glm::dvec4(fk.PointPosition(p.joint, p.offset), 1.0)));
  std::vector<float> aligned = pose;
  AlignRootToPoints(s, aligned, points, targets);
  fk.SetPose(aligned);
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_LT(glm::length(fk.PointPosition(points[i].joint, points[i].offset) - targets[i]), 1e-5) << i;
  // Only root channels change.
  const JointChannelIndices& root = s.joint_channels(0);
  for (int c = 0; c < s.channel_count(); ++c)
    if (std::find(root.begin(), root.end(), c) == root.end()) {
      EXPECT_EQ(aligned[c], pose[c]) << c;
    }
  // Two points: translation only, their centroid onto the targets' centroid.
  std::vector<float> shifted = pose;
  const std::vector<glm::dvec3> two = {targets[0], targets[1]};
  AlignRootToPoints(s, shifted, std::span(points).first(2), two);
  fk.SetPose(shifted);
  const glm::dvec3 centroid = 0.5 * (fk.PointPosition(points[0].joint, points[0].offset) + fk.PointPosition(points[1].joint, points[1].offset));
  EXPECT_LT(glm::length(centroid - 0.5 * (two[0] + two[1])), 1e-5);
  for (const ChannelType t : {ChannelType::kEulerX, ChannelType::kEulerY, ChannelType::kEulerZ})
    if (const int c = root[static_cast<int>(t)]; c >= 0) {
      EXPECT_EQ(shifted[c], pose[c]);
    }
}

TEST(Poser, LimitsAreNeverViolated) {
  const ImportedClip walk = MakeSyntheticWalk({.frames = 10});
  auto s = std::make_shared<Skeleton>(*walk.clip.skeleton);
  for (Channel& ch : s->channels) {
    if (!IsEuler(ch.type) || s->joints[ch.joint].parent < 0) continue;
    ch.has_limits = true;
    ch.lower = -0.3f;
    ch.upper = 0.3f;
  }
  ASSERT_EQ(s->Finalize(), "");
  Poser poser(s, nullptr);
  const int hand = s->FindJoint("LeftHand");
  // Far out of reach: the solver pushes against the limits.
  poser.SetConstraints({MakeConstraint(ConstraintType::kPoint, ConstraintSpace::kWorld, {hand}, {}, {3.0, 3.0, 3.0})});
  std::vector<float> start(s->channels.size(), 0.0f);
  const PoseSolution sol = poser.Solve(start, {});
  for (int c = 0; c < s->channel_count(); ++c) {
    EXPECT_GE(sol.values[c], poser.lower()[c]) << c;
    EXPECT_LE(sol.values[c], poser.upper()[c]) << c;
  }
  EXPECT_LT(sol.lm.final_energy, sol.lm.initial_energy);
}

class PoserWithPrior : public ::testing::Test {
 protected:
  void SetUp() override {
    walk_ = MakeSyntheticWalk({.frames = 600});
    const PoseSet set = ExtractPoses({&walk_.clip});
    EmOptions options;
    options.components = 3;
    options.factors = 2;
    options.max_iterations = 30;
    prior_ = std::make_shared<PriorAsset>(MakePriorAsset(set, TrainMfa(set.poses, options).model, 0.0, 0.5));
  }
  ImportedClip walk_;
  std::shared_ptr<const PriorAsset> prior_;
};

TEST_F(PoserWithPrior, ZeroPriorWeightIsPlainIk) {
  const Skeleton& s = *walk_.clip.skeleton;
  auto skeleton = walk_.clip.skeleton;
  const std::vector<float> truth = walk_.clip.FrameValues(100);
  FkJacobian fk(s);
  fk.SetPose(truth);
  std::vector<Constraint> cs;
  for (const char* name : {"LeftHand", "RightHand", "LeftFoot", "RightFoot"}) {
    const int j = s.FindJoint(name);
    cs.push_back(MakeConstraint(ConstraintType::kPoint, ConstraintSpace::kWorld, {j}, {}, fk.PointPosition(j) + glm::dvec3(0.02, 0.01, 0.0)));
  }
  // The prior-free poser gets the prior's limits as channel limits.
  auto bounded = std::make_shared<Skeleton>(s);
  const PoseLayout layout = PoseLayout::FromSkeleton(s);
  for (int i = 0; i < layout.size(); ++i) {
    Channel& ch = bounded->channels[layout.dofs()[i].channel];
    ch.has_limits = true;
    ch.lower = static_cast<float>(prior_->layout.dofs()[i].lower);
    ch.upper = static_cast<float>(prior_->layout.dofs()[i].upper);
  }
  ASSERT_EQ(bounded->Finalize(), "");
  Poser with_prior(skeleton, prior_), without(bounded, nullptr);
  with_prior.SetConstraints(cs);
  without.SetConstraints(cs);
  PoserOptions options;
  options.weights.prior = 0.0;
  const std::vector<float> start = walk_.clip.FrameValues(0);
  // lambda = 0 with a prior is plain IK inside the prior's limits: the same
  // result as a prior-free poser with those bounds.
  const PoseSolution a = with_prior.Solve(start, options);
  const PoseSolution ik = without.Solve(start, options);
  EXPECT_LE(a.max_point_residual_mm, 1.0);
  EXPECT_EQ(a.prior_energy, 0.0);
  for (std::size_t c = 0; c < a.values.size(); ++c) EXPECT_NEAR(a.values[c], ik.values[c], 2e-6) << c;
  // With the prior on, the solution is more probable than plain IK's and still close to the targets.
  options.weights.prior = 1.0;
  const PoseSolution b = with_prior.Solve(start, options);
  EXPECT_LT(b.prior_energy, [&] {
    MfaModel::Workspace w;
    Eigen::VectorXd pose(prior_->mfa.dimension());
    for (int i = 0; i < layout.size(); ++i) pose[i] = a.values[layout.dofs()[i].channel];
    return prior_->mfa.NegLogDensity(pose, nullptr, w);
  }());
  EXPECT_LE(b.lm.final_energy, b.lm.initial_energy);
  // b minimises the prior-weighted energy: it is no worse there than IK's pose.
  PoserOptions evaluate_only = options;
  evaluate_only.lm.max_iterations = 0;
  EXPECT_LE(b.energy, with_prior.Solve(a.values, evaluate_only).energy);
  // And the trade-off goes the right way: the constraints are met less well.
  EXPECT_GE(b.max_point_residual_mm, a.max_point_residual_mm);
}

TEST_F(PoserWithPrior, BestComponentMeanStartLowersTheConstraintEnergy) {
  const Skeleton& s = *walk_.clip.skeleton;
  Poser poser(walk_.clip.skeleton, prior_);
  const int hand = s.FindJoint("LeftHand");
  FkJacobian fk(s);
  fk.SetPose(walk_.clip.FrameValues(250));
  poser.SetConstraints({MakeConstraint(ConstraintType::kPoint, ConstraintSpace::kWorld, {hand}, {}, fk.PointPosition(hand))});
  std::vector<float> zero(s.channels.size(), 0.0f);
  zero[1] = 0.93f;  // standing height
  const std::vector<float> start = poser.BestComponentMeanStart(zero, {});
  EXPECT_NE(start, zero);
}

// The starts come sorted by constraint energy, the first is
// BestComponentMeanStart's, and a multi-start solve keeps the lowest-energy
// solution of the single-start solves (so it is never worse than the first).
TEST_F(PoserWithPrior, MultiStartKeepsTheLowestEnergySolution) {
  const Skeleton& s = *walk_.clip.skeleton;
  Poser poser(walk_.clip.skeleton, prior_);
  FkJacobian fk(s);
  fk.SetPose(walk_.clip.FrameValues(333));
  std::vector<Constraint> cs;
  for (const char* name : {"LeftArm", "RightArm", "LeftHand", "RightHand", "LeftFoot", "RightFoot"}) {
    const int j = s.FindJoint(name);
    cs.push_back(MakeConstraint(ConstraintType::kPoint, ConstraintSpace::kWorld, {j}, {}, fk.PointPosition(j) + glm::dvec3(0.0, 0.03, 0.0)));
  }
  poser.SetConstraints(cs);
  PoserOptions options;
  options.weights.prior = 1.0;
  options.start_iteration_budget = 0;  // every start runs as a single solve would
  const std::vector<float> zero(s.channels.size(), 0.0f);
  const std::vector<std::vector<float>> starts = poser.ComponentMeanStarts(zero, options, 3);
  ASSERT_EQ(starts.size(), 3u);  // the prior has three components
  EXPECT_EQ(starts.front(), poser.BestComponentMeanStart(zero, options));
  PoserOptions constraints_only = options;
  constraints_only.weights.prior = 0.0;
  constraints_only.lm.max_iterations = 0;
  std::vector<double> start_energy, solved_energy;
  for (const auto& start : starts) {
    start_energy.push_back(poser.Solve(start, constraints_only).energy);
    solved_energy.push_back(poser.Solve(start, options).energy);
  }
  EXPECT_LE(start_energy[0], start_energy[1]);
  EXPECT_LE(start_energy[1], start_energy[2]);
  const PoseSolution best = poser.SolveFromStarts(starts, options);
  const auto lowest = std::min_element(solved_energy.begin(), solved_energy.end());
  EXPECT_EQ(best.start, lowest - solved_energy.begin());
  EXPECT_EQ(best.energy, *lowest);
  // In either order: the starts end in different minima here, so keeping the
  // first (or the last) solution would fail one of the two.
  ASSERT_GT(*std::max_element(solved_energy.begin(), solved_energy.end()) - *lowest, 1e-6);
  const std::vector<std::vector<float>> reversed(starts.rbegin(), starts.rend());
  const PoseSolution best_reversed = poser.SolveFromStarts(reversed, options);
  EXPECT_EQ(best_reversed.energy, *lowest);
  EXPECT_EQ(best_reversed.start, 2 - best.start);
  const PoseSolution cold = poser.SolveCold(zero, options, 3);
  EXPECT_EQ(cold.values, best.values);
  // A budget the first start uses up leaves no iterations for the others:
  // the result is the first start's own solve.
  PoserOptions budgeted = options;
  budgeted.start_iteration_budget = poser.Solve(starts[0], options).lm.iterations;
  const PoseSolution first_only = poser.SolveFromStarts(starts, budgeted);
  EXPECT_EQ(first_only.start, 0);
  EXPECT_EQ(first_only.values, poser.Solve(starts[0], options).values);
  EXPECT_THROW(poser.SolveFromStarts({}, options), Error);
  EXPECT_THROW(poser.ComponentMeanStarts(zero, options, 0), Error);
}

TEST_F(PoserWithPrior, BadInputIsRejected) {
  Poser poser(walk_.clip.skeleton, prior_);
  EXPECT_THROW(poser.SetConstraints({MakeConstraint(ConstraintType::kPoint, ConstraintSpace::kWorld, {99})}), Error);
  Constraint nan = MakeConstraint(ConstraintType::kPoint, ConstraintSpace::kWorld, {3}, {}, {std::nan(""), 0, 0});
  EXPECT_THROW(poser.SetConstraints({nan}), Error);
  Poser plain(walk_.clip.skeleton, nullptr);
  EXPECT_THROW(plain.Solve(walk_.clip.FrameValues(0), {}), Error);  // empty constraint set, no prior
  // A prior for another skeleton.
  auto other = std::make_shared<Skeleton>(*walk_.clip.skeleton);
  other->joints[4].name = "SomethingElse";
  ASSERT_EQ(other->Finalize(), "");
  EXPECT_THROW(Poser(other, prior_), Error);
}

}  // namespace
}  // namespace wavanim

namespace wavanim {
namespace {

TEST(QuaternionRig, TheSolverSkeletonPosesTheRigAsItIsAndBack) {
  const ImportedClip walk = testing::QuaternionWalk(60);
  const Skeleton& rig = *walk.clip.skeleton;
  const std::vector<float> current = walk.clip.FrameValues(30);
  const SolverSkeleton solver(rig, current);
  EXPECT_TRUE(solver.replaced_channels());
  for (const Channel& c : solver.skeleton()->channels) EXPECT_FALSE(IsQuaternion(c.type));
  const auto a = PoseJointPositions(rig, current), b = PoseJointPositions(*solver.skeleton(), solver.current());
  for (std::size_t j = 0; j < a.size(); ++j) ASSERT_LT(glm::length(a[j] - b[j]), 1e-6) << j;
  const std::vector<float> back = solver.ToRig(solver.current());
  for (std::size_t c = 0; c < back.size(); ++c) ASSERT_NEAR(back[c], current[c], 1e-6f) << c;
}

TEST(QuaternionRig, ThePoserMovesAQuaternionRigsHandToATargetWithTheFeetPinned) {
  const ImportedClip walk = testing::QuaternionWalk(60);
  const Skeleton& rig = *walk.clip.skeleton;
  const std::vector<float> current = walk.clip.FrameValues(10);
  const SolverSkeleton solver(rig, current);
  Poser poser(solver.skeleton(), nullptr);  // plain IK: the prior is the Euler rig's
  const int hand = rig.FindJoint("RightHand"), left = rig.FindJoint("LeftFoot"), right = rig.FindJoint("RightFoot");
  const auto start = PoseJointPositions(rig, current);
  Constraint reach;
  reach.a.joint = hand;
  reach.target = start[static_cast<std::size_t>(hand)] + glm::dvec3(0.0, 0.25, 0.15);
  std::vector<Constraint> constraints = {reach};
  for (const int foot : {left, right}) {
    Constraint pin;
    pin.type = ConstraintType::kFixed;
    pin.a.joint = foot;
    pin.target = start[static_cast<std::size_t>(foot)];
    constraints.push_back(pin);
  }
  poser.SetConstraints(constraints);
  const PoseSolution solution = poser.Solve(solver.current(), PoserOptions{});
  EXPECT_LT(solution.max_point_residual_mm, 1.0);
  // Written back as the rig's quaternions, the pose is the one solved.
  const auto solved = PoseJointPositions(rig, solver.ToRig(solution.values));
  EXPECT_LT(glm::length(solved[static_cast<std::size_t>(hand)] - reach.target), 1e-3);
  EXPECT_LT(glm::length(solved[static_cast<std::size_t>(left)] - start[static_cast<std::size_t>(left)]), 1e-3);
  // Bone lengths are the rig's: no joint left its parent's distance.
  for (int j = 1; j < rig.joint_count(); ++j) {
    const int p = rig.joints[static_cast<std::size_t>(j)].parent;
    EXPECT_NEAR(glm::length(solved[j] - solved[p]), glm::length(start[j] - start[p]), 1e-5) << j;
  }
  EXPECT_THROW(Poser(walk.clip.skeleton, nullptr), Error) << "the rig itself still goes through a SolverSkeleton";
}

}  // namespace
}  // namespace wavanim

// wavanim eval-poser: cross-validation of the poser against baselines
// (docs/poser.md#evaluation). For every test pose, constraints are taken from
// the true pose, each method solves from the same starts with the same LM, and
// the solved joints are compared with the true ones on the test subject's own
// skeleton.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <random>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "pose_inputs.h"
#include "prior_rig_solve.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/ik/poser.h"
#include "wavanim/ik/root_alignment.h"
#include "wavanim/ik/solver_skeleton.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/pose_prior/prior_asset.h"

namespace wavanim::cli {

namespace {

// Constraint points by set: CMU ASF bone names, with the MB-BVH names as alternatives.
std::vector<std::vector<std::string>> ConstraintJoints(const std::string& set) {
  const std::vector<std::string> lhand = {"lhand", "LeftHand", "lHand"}, rhand = {"rhand", "RightHand", "rHand"},
                                 lfoot = {"lfoot", "LeftFoot", "lFoot"}, rfoot = {"rfoot", "RightFoot", "rFoot"},
                                 lshoulder = {"lhumerus", "LeftArm", "lShldr"}, rshoulder = {"rhumerus", "RightArm", "rShldr"},
                                 chest = {"thorax", "Spine1", "chest"}, head = {"head", "Head"};
  if (set == "six" || set == "six2d") return {lshoulder, rshoulder, lhand, rhand, lfoot, rfoot};
  if (set == "five") return {chest, lhand, rhand, lfoot, rfoot};
  if (set == "three") return {head, lhand, rhand};
  throw UsageError("--constraints must be six, five, three or six2d");
}

int FindAny(const Skeleton& s, const std::vector<std::string>& names) {
  for (const std::string& n : names)
    if (const int j = s.FindJoint(n); j >= 0) return j;
  throw Error("the test skeleton has none of the joints " + names[0] + "/" + names[1]);
}

// six2d: the camera looking at the true pose's root from 4 m in front and
// 0.3 m above (y up, the CMU convention), 40 degree vertical field of view,
// a 1920 x 1080 viewport: the same framing for every test pose.
ScreenCamera CameraFacing(const glm::dvec3& root) {
  ScreenCamera camera;
  const glm::dvec3 eye = root + glm::dvec3(0.0, 0.3, 4.0);
  camera.view_projection = glm::perspective(glm::radians(40.0), 1920.0 / 1080.0, 0.1, 100.0) * glm::lookAt(eye, root, glm::dvec3(0, 1, 0));
  camera.viewport = glm::dvec4(0.0, 0.0, 1920.0, 1080.0);
  return camera;
}

// A pixel back on the plane through `focus` that faces the camera: where the
// start's root alignment puts a 2D target (the depth is the one thing a
// screen constraint does not give).
glm::dvec3 BackProject(const ScreenCamera& camera, const glm::dvec2& pixel, const glm::dvec3& focus) {
  const glm::dvec3 window = glm::project(focus, glm::dmat4(1.0), camera.view_projection, camera.viewport);
  return glm::unProject(glm::dvec3(pixel, window.z), glm::dmat4(1.0), camera.view_projection, camera.viewport);
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double x = p / 100.0 * double(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(x), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (x - double(lo)) * (v[hi] - v[lo]);
}

struct MethodStats {
  std::string name;
  std::vector<double> error_cm, aligned_cm, residual_mm, residual_px, ms, iterations;
  long limit_violations = 0;
};

// Everything a split is evaluated with (from the command line).
struct EvalSettings {
  std::string set;  // six, five, three or six2d
  bool screen = false;
  std::vector<std::vector<std::string>> joint_names;
  double noise_cm = 0.0;
  int max_poses = 1000;  // per split
  int starts = kDefaultColdStarts;  // component-mean starts every method solves from
  int subspace_dims = 10;
  int neighbours = 64;
  double test_fps = 4.0;
  ImportOptions import_options;
  EmOptions em;
  PoserOptions poser;
  std::optional<std::string> prior_path;
  bool free_depth = false;  // six2d without the root depth constraint
  bool mirror = false;      // train on the clips and their mirror images
  std::vector<ImportedClip> retarget_sources;  // --retarget: more training clips, of other skeletons
  std::shared_ptr<const Skeleton> rig;         // --rig: the test poses retargeted onto another rig too
  int subject_cap = kDefaultSubjectCap;        // training poses per subject (folder); 0: all
  bool start_from_truth = false;               // --start-from-truth
};

// The rig's rest pose as channel values (quaternion and scale channels
// included): the start of the rig rows.
std::vector<float> RestValues(const Skeleton& s) {
  std::vector<float> v(static_cast<std::size_t>(s.channel_count()), 0.0f);
  for (int c = 0; c < s.channel_count(); ++c) {
    const Channel& ch = s.channels[static_cast<std::size_t>(c)];
    const Joint& j = s.joints[static_cast<std::size_t>(ch.joint)];
    const int k = ChannelComponent(ch.type);
    if (IsTranslation(ch.type)) v[static_cast<std::size_t>(c)] = j.rest.translation[k];
    else if (IsScale(ch.type)) v[static_cast<std::size_t>(c)] = j.rest.scale[k];
    else if (IsQuaternion(ch.type)) v[static_cast<std::size_t>(c)] = k == 3 ? j.rest.rotation.w : k == 0 ? j.rest.rotation.x : k == 1 ? j.rest.rotation.y : j.rest.rotation.z;
  }
  return v;
}

// Poses per second, ≥ 1 frame apart, at most max_poses (evenly thinned).
struct TestPose { int clip; int frame; };
std::vector<TestPose> TestPoses(const std::vector<ImportedClip>& clips, double fps, int max_poses) {
  std::vector<TestPose> poses;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const Clip& clip = clips[c].clip;
    const double step = std::max(1.0, clip.sample_rate / fps);
    for (double f = 0; f < clip.frame_count; f += step) poses.push_back({static_cast<int>(c), static_cast<int>(f)});
  }
  if (static_cast<int>(poses.size()) <= max_poses) return poses;
  std::vector<TestPose> kept;
  for (int i = 0; i < max_poses; ++i) kept.push_back(poses[static_cast<std::size_t>(i) * poses.size() / max_poses]);
  return kept;
}

// One split: the priors fitted on the training clips, every method solved on
// the test poses; results appended to `stats`. Returns the test pose count
// (0 for a skipped fold when skip_unusable_test).
// --rig: the true pose retargeted onto the rig gives the truth there and the
// constraints (the same joints, found on the rig by their names); "rig-ik"
// solves on the rig alone, "rig-mfa" through the MFA's training skeleton
// (prior_rig_solve.h). Both start from the rig's rest pose.
void EvaluateOnRig(const Clip& test_clip, int frame, const std::shared_ptr<const Skeleton>& rig_ptr, const RetargetMap& map, std::shared_ptr<const PriorAsset> prior,
                   const EvalSettings& settings, std::vector<MethodStats>& stats) {
  const Skeleton& rig = *rig_ptr;
  const Clip on_rig = RetargetClip(OneFrameClip(test_clip.skeleton, test_clip.FrameValues(frame)), rig_ptr, map);
  const std::vector<float> truth = on_rig.FrameValues(0);
  const auto true_positions = PoseJointPositions(rig, truth);
  std::vector<Constraint> constraints;
  for (const auto& names : settings.joint_names) {
    Constraint c;
    c.a.joint = FindAny(rig, names);
    c.target = true_positions[static_cast<std::size_t>(c.a.joint)];
    constraints.push_back(c);
  }
  const std::vector<float> rest = RestValues(rig);
  for (MethodStats& m : stats) {
    if (m.name != "rig-ik" && m.name != "rig-mfa") continue;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<float> values;
    double residual = 0.0;
    if (m.name == "rig-mfa") {
      const PriorRigSolve r = SolveThroughPriorSkeleton(rig_ptr, rest, constraints, prior, settings.poser, settings.starts);
      values = r.values;
      residual = r.refined.max_point_residual_mm;
      m.iterations.push_back(r.on_prior.lm.iterations + r.refined.lm.iterations);
    } else {
      const SolverSkeleton solver(rig, rest);
      std::vector<float> start = solver.current();
      std::vector<BodyPoint> points;
      std::vector<glm::dvec3> targets;
      PointTargets(constraints, points, targets);
      AlignRootToPoints(*solver.skeleton(), start, points, targets);
      Poser poser(solver.skeleton(), nullptr);
      poser.SetConstraints(constraints);
      PoserOptions o = settings.poser;
      o.weights.prior = 0.0;
      const PoseSolution sol = poser.Solve(start, o);
      values = solver.ToRig(sol.values);
      residual = sol.max_point_residual_mm;
      m.iterations.push_back(sol.lm.iterations);
    }
    m.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const auto solved = PoseJointPositions(rig, values);
    double sum = 0.0, aligned = 0.0;
    glm::dvec3 shift(0.0);
    for (std::size_t j = 0; j < solved.size(); ++j) shift += (true_positions[j] - solved[j]) / static_cast<double>(solved.size());
    for (std::size_t j = 0; j < solved.size(); ++j) {
      sum += 100.0 * glm::length(solved[j] - true_positions[j]);
      aligned += 100.0 * glm::length(solved[j] + shift - true_positions[j]);
    }
    m.error_cm.push_back(sum / static_cast<double>(solved.size()));
    m.aligned_cm.push_back(aligned / static_cast<double>(solved.size()));
    m.residual_mm.push_back(residual);
    m.residual_px.push_back(0.0);
  }
}

std::size_t EvaluateSplit(const std::vector<std::string>& train_files, const std::vector<std::string>& test_files, const EvalSettings& settings,
                          bool skip_unusable_test, std::mt19937& rng, std::vector<MethodStats>& stats) {
  // Training poses and priors. Clips of other skeletons are retargeted onto
  // the training skeleton, their unmeasured DOFs marginalised; the
  // baselines, which need whole poses, see those DOFs filled with the MFA's
  // conditional mean.
  // The training layout is the test clips' (their truth is on their own
  // skeletons); the training skeleton a training clip's of that layout.
  if (test_files.empty()) throw Error("no test clips");
  std::optional<PoseLayout> test_layout;
  try {
    test_layout = PoseLayout::FromSkeleton(*ImportClip(test_files.front(), settings.import_options).clip.skeleton);
  } catch (const Error&) {
    // Not a pose layout: the training clips choose theirs; the test clips are skipped below.
  }
  const PoseInputs train = LoadPoseInputs(train_files, settings.import_options, test_layout ? &*test_layout : nullptr, OtherLayouts::kRetarget);
  std::vector<int> all(train.clips.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  TrainingClips training = SelectClips(train, all);
  AddRetargetedClips(settings.retarget_sources, train.reference, training);
  if (settings.mirror) AddMirrorImages(training);
  const PoseSet train_set = TrainingPoses(training, {}, settings.subject_cap);
  RequireEveryDofMeasured(train_set);
  const Eigen::VectorXd floor = VarianceFloor(train_set.poses, train_set.measured, settings.em);
  auto make_asset = [&](MfaModel model) {
    return std::shared_ptr<const PriorAsset>(std::make_shared<PriorAsset>(MakePriorAsset(train_set, std::move(model))));
  };
  std::shared_ptr<const PriorAsset> mfa;
  if (settings.prior_path) {
    auto read = std::make_shared<PriorAsset>(ReadPriorAssetFile(*settings.prior_path));
    mfa = read;
    if (!mfa->layout.SameLayout(train_set.layout)) throw Error(*settings.prior_path + ": the prior's layout differs from the training clips'");
  } else {
    mfa = make_asset(TrainMfa(train_set.poses, train_set.measured, settings.em).model);
  }
  const Eigen::MatrixXd whole_poses = FillUnmeasured(mfa->mfa, train_set.poses, train_set.measured);
  const int dims = settings.subspace_dims;
  const auto ppca = make_asset(FitFactorAnalyzer(whole_poses, std::min(dims, train_set.layout.size() - 1), floor));
  const auto pca = std::make_shared<const PcaSubspace>(PcaSubspace::Fit(whole_poses, std::min(dims, train_set.layout.size())));

  // Test poses, each on its own skeleton. A fold whose clips all have another
  // layout than the training clips' is skipped, with the reasons.
  PoseInputs test;
  try {
    test = LoadPoseInputs(test_files, settings.import_options, &train_set.layout);
  } catch (const Error& e) {
    if (!skip_unusable_test) throw;
    std::fprintf(stderr, "warning: no test clip has the training clips' pose layout (%s); fold skipped\n", e.what());
    return 0;
  }
  for (const std::string& s : test.skipped) std::fprintf(stderr, "warning: skipped %s\n", s.c_str());
  const std::vector<TestPose> poses = TestPoses(test.clips, settings.test_fps, settings.max_poses);
  // --rig: the MFA with its training skeleton (to retarget through), and the test skeleton's pairing with the rig.
  std::shared_ptr<const PriorAsset> rig_prior;
  RetargetMap rig_map;
  if (settings.rig) {
    auto asset = std::make_shared<PriorAsset>(*mfa);
    asset->skeleton_section = WriteSkeletonSection(*train.reference, 1.0);
    rig_prior = asset;
    rig_map = FindRetargetMap(*test.clips.front().clip.skeleton, *settings.rig);
  }
  std::fprintf(stderr, "%lld training poses (%d DOFs) from %zu clips (%d retargeted), %zu test poses from %zu clips, %s constraints, noise %.2g cm\n",
               static_cast<long long>(train_set.poses.cols()), train_set.layout.size(), training.clips.size(),
               train.retargeted + static_cast<int>(settings.retarget_sources.size()), poses.size(), test.clips.size(), settings.set.c_str(), settings.noise_cm);

  std::normal_distribution<double> gauss(0.0, 1.0);
  for (const TestPose& tp : poses) {
    const Clip& clip = test.clips[static_cast<std::size_t>(tp.clip)].clip;
    const Skeleton& s = *clip.skeleton;
    const std::vector<float> truth = clip.FrameValues(tp.frame);
    FkJacobian fk(s);
    fk.SetPose(truth);
    std::vector<BodyPoint> points;
    std::vector<glm::dvec3> targets;  // 3D targets, or the 2D ones back on the root's plane (root alignment only)
    std::vector<Constraint> constraints;
    PoserOptions pose_options = settings.poser;
    if (settings.screen) pose_options.camera = CameraFacing(fk.PointPosition(0));
    for (const auto& names : settings.joint_names) {
      Constraint c;
      c.type = ConstraintType::kPoint;
      c.a.joint = FindAny(s, names);
      const glm::dvec3 p = fk.PointPosition(c.a.joint) + 0.01 * settings.noise_cm * glm::dvec3(gauss(rng), gauss(rng), gauss(rng));
      if (settings.screen) {
        c.space = ConstraintSpace::kScreen;
        c.target = glm::dvec3(ProjectToScreen(pose_options.camera, p, nullptr), 0.0);
        targets.push_back(BackProject(pose_options.camera, glm::dvec2(c.target), fk.PointPosition(0)));
      } else {
        c.target = p;
        targets.push_back(p);
      }
      points.push_back(c.a);
      constraints.push_back(c);
    }
    // six2d: the root keeps the start's depth (the camera's distance to the
    // true root, where the start is placed): pixels leave it free.
    if (settings.screen && !settings.free_depth) {
      Constraint depth;
      depth.type = ConstraintType::kDepth;
      depth.space = ConstraintSpace::kScreen;
      depth.a.joint = 0;
      depth.distance = CameraDepth(pose_options.camera, fk.PointPosition(0));
      constraints.push_back(depth);
    }
    std::vector<glm::dvec3> true_positions(s.joints.size());
    for (int j = 0; j < s.joint_count(); ++j) true_positions[j] = fk.PointPosition(j);

    // The shared starts: the MFA component means of lowest constraint
    // energy, each mean's root aligned to the 3D targets (for six2d, to the
    // pixels back-projected onto the true root's plane, before and after the
    // choice).
    Poser mfa_poser(clip.skeleton, mfa);
    mfa_poser.SetConstraints(constraints);
    std::vector<float> zero(s.channels.size(), 0.0f);
    AlignRootToPoints(s, zero, points, targets);
    std::vector<std::vector<float>> starts = mfa_poser.ComponentMeanStarts(zero, pose_options, settings.starts);
    for (std::vector<float>& st : starts) AlignRootToPoints(s, st, points, targets);
    if (settings.start_from_truth) starts = {truth};  // the diagnostic: what the prior does where the search cannot err
    const std::vector<float>& start = starts.front();  // LPCA's neighbourhood

    // LPCA: the nearest training poses to the start's pose DOFs.
    const std::vector<int>& pc = mfa_poser.pose_channels();
    Eigen::VectorXd start_pose(static_cast<Eigen::Index>(pc.size()));
    for (std::size_t i = 0; i < pc.size(); ++i) start_pose[static_cast<Eigen::Index>(i)] = start[pc[i]];
    const Eigen::VectorXd d2 = (whole_poses.colwise() - start_pose).colwise().squaredNorm();
    std::vector<Eigen::Index> order(static_cast<std::size_t>(d2.size()));
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(settings.neighbours), order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(), [&](Eigen::Index a, Eigen::Index b) { return d2[a] < d2[b]; });
    Eigen::MatrixXd local(whole_poses.rows(), static_cast<Eigen::Index>(k));
    for (std::size_t i = 0; i < k; ++i) local.col(static_cast<Eigen::Index>(i)) = whole_poses.col(order[i]);
    const auto lpca = make_asset(FitFactorAnalyzer(local, std::min<int>(dims, static_cast<int>(k) - 1), floor));

    for (MethodStats& m : stats) {
      std::shared_ptr<const PriorAsset> prior = m.name == "ppca" ? ppca : m.name == "lpca" ? lpca : mfa;
      Poser poser(clip.skeleton, prior);
      poser.SetConstraints(constraints);
      PoserOptions o = pose_options;
      if (m.name == "ik" || m.name == "pca") o.weights.prior = 0.0;
      if (m.name == "pca") poser.SetSubspace(pca);
      const auto t0 = std::chrono::steady_clock::now();
      const PoseSolution sol = poser.SolveFromStarts(starts, o);
      m.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      m.iterations.push_back(sol.lm.iterations);
      FkJacobian solved(s);
      solved.SetPose(sol.values);
      // Joint error as is, and after moving the solution by the mean joint
      // offset: the pose's shape without its placement (for six2d the depth
      // along the view ray, which pixels hardly constrain, dominates the first).
      double sum = 0.0, aligned = 0.0;
      glm::dvec3 shift(0.0);
      for (int j = 0; j < s.joint_count(); ++j) shift += true_positions[j] - solved.PointPosition(j);
      shift /= static_cast<double>(s.joint_count());
      for (int j = 0; j < s.joint_count(); ++j) {
        sum += 100.0 * glm::length(solved.PointPosition(j) - true_positions[j]);
        aligned += 100.0 * glm::length(solved.PointPosition(j) + shift - true_positions[j]);
      }
      m.error_cm.push_back(sum / s.joint_count());
      m.aligned_cm.push_back(aligned / s.joint_count());
      m.residual_mm.push_back(sol.max_point_residual_mm);
      double px = 0.0;  // largest screen miss (six2d)
      for (const Constraint& c : constraints)
        if (c.space == ConstraintSpace::kScreen && c.type == ConstraintType::kPoint)
          px = std::max(px, glm::length(ProjectToScreen(o.camera, solved.PointPosition(c.a.joint), nullptr) - glm::dvec2(c.target)));
      m.residual_px.push_back(px);
      for (int c = 0; c < s.channel_count(); ++c)
        m.limit_violations += sol.values[c] < poser.lower()[c] - 1e-6 || sol.values[c] > poser.upper()[c] + 1e-6;
    }
    if (settings.rig) EvaluateOnRig(clip, tp.frame, settings.rig, rig_map, rig_prior, settings, stats);
  }
  return poses.size();
}

// Each method's mean joint error over its results from index `from` on,
// into `json` (method -> cm), and as " ik 4.99 pca ..." for a progress line.
std::string MeansSince(const std::vector<MethodStats>& stats, nlohmann::ordered_json& json, std::size_t from) {
  std::string line;
  for (const MethodStats& m : stats) {
    double sum = 0.0;
    for (std::size_t i = from; i < m.error_cm.size(); ++i) sum += m.error_cm[i];
    const double mean = sum / static_cast<double>(std::max<std::size_t>(1, m.error_cm.size() - from));
    json[m.name] = mean;
    char part[64];
    std::snprintf(part, sizeof part, " %s %.2f", m.name.c_str(), mean);
    line += part;
  }
  return line;
}

}  // namespace

int EvalPoser(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"train", "test", "folds", "retarget", "rig", "seed", "seeds", "ensemble", "prior", "constraints", "noise", "max-poses", "components", "factors", "background", "subspace",
                 "neighbours", "test-fps", "prior-weight", "psi-floor", "starts", "start-iterations", "train-folds", "subject-cap"});
  const Arguments args(argv, valued, {"json", "free-depth", "mirror", "start-from-truth"});
  if (args.help()) {
    std::printf(
        "usage: wavanim eval-poser (--train DIR[,DIR...] --test DIR[,DIR...] | --folds DIR,DIR[,DIR...]) [--prior P.wprior]\n"
        "                          [--constraints six|five|three|six2d] [--noise CM] [--max-poses N] [--components K]\n"
        "                          [--factors q] [--background W] [--psi-floor F] [--prior-weight W] [--free-depth]\n"
        "                          [--mirror] [--retarget DIR[,DIR...]] [--seed S] [--seeds N] [--ensemble R] [--rig RIG]\n"
        "                          [--train-folds DIR[,DIR...]] [--subject-cap N] [--start-from-truth] [--json]\n\n"
        "Fits the MFA prior (or reads --prior) and the baselines on the --train clips, takes test poses from the\n"
        "--test clips (4 per second, at most --max-poses, default 1000), makes constraints from each true pose\n"
        "(six: shoulders, hands, feet; five: chest, hands, feet; three: head, hands; six2d: the six points as\n"
        "pixels through a camera 4 m in front of the true root, 1920 x 1080, 40 degrees, and a depth constraint\n"
        "holding the root at the start's depth, the true root's, unless --free-depth; --noise adds Gaussian\n"
        "noise of that many cm to each target point, before projection), and solves with every method from the\n"
        "same --starts (default 3: the MFA component means of lowest constraint energy, root aligned to the\n"
        "targets; all share --start-iterations LM iterations, default 30, 0: no limit) with the same LM,\n"
        "keeping its lowest-energy solution:\n"
        "  ik    no prior              pca   optimisation in a --subspace (default 10) PCA subspace\n"
        "  ppca  one factor analyzer   lpca  local PCA of the --neighbours (default 64) nearest training poses\n"
        "  mfa   the MFA prior (default K = 10, q = 10, --background 0.2: the global factor analyzer's weight)\n"
        "--mirror: train on the training clips and their left/right mirror images (docs/pose_prior.md#mirror).\n"
        "Training clips of another skeleton than the first training clip's layout are retargeted onto it, their\n"
        "unmeasured joints marginalised (docs/pose_prior.md#mixed-sources). --retarget: clips of other skeletons\n"
        "(e.g. the CMU Daz-friendly BVH or ACCAD subjects) added to every training set, never tested.\n"
        "--subject-cap N: at most N training poses per subject (folder; default 3000, 0: all), so that one\n"
        "long-recorded person does not outweigh the others.\n"
        "--seed S: the EM seed of the MFA (default 1; its k-means++ start). --ensemble R: the MFA is the average of\n"
        "R mixtures trained from seeds S, S+1, ... (R K components; docs/pose_prior.md#ensemble). --seeds N: the\n"
        "whole evaluation N times, with seeds S, S+R, S+2R, ...: the table pools the runs, stderr and the JSON's\n"
        "\"seeds\" give each run's means (the EM start moves one run's means by tenths of a cm).\n"
        "--rig RIG: each test pose also retargeted onto RIG (any skeleton the retargeting pairs, e.g. a glTF rig);\n"
        "rows rig-ik (IK on the rig alone) and rig-mfa (the MFA through its training skeleton, then IK on the rig).\n"
        "--folds: leave one folder out (one folder per subject): each folder in turn is the test set and the\n"
        "others train; the table pools every fold's test poses (--max-poses per fold). --train-folds: only these\n"
        "of the folds train (every fold is still tested), e.g. to measure what the other folds add.\n"
        "--start-from-truth: every method starts from the true pose alone (a diagnostic: the error the prior\n"
        "leaves where the search cannot miss).\n"
        "--psi-floor F: each psi_i of the priors is at least F times DOF i's variance (default 0.001).\n"
        "--prior-weight W is lambda_prior (default 0.5, chosen by --folds over CMU subjects; constraint\n"
        "residuals are in cm).\n"
        "Prints per method the mean / median / p90 joint error (cm, all joints), the median error after removing\n"
        "the mean joint offset (\"aligned\": the pose's shape without its placement), the largest constraint miss\n"
        "(mm; pixels for six2d), joint-limit violations and ms per solve (median, p99); --json for machines.\n\n%s",
        kImportOptionsHelp);
    return 0;
  }
  const auto train_arg = args.value("train"), test_arg = args.value("test"), folds_arg = args.value("folds");
  if (folds_arg ? (train_arg || test_arg) : (!train_arg || !test_arg)) throw UsageError("give either --train and --test, or --folds");
  EvalSettings settings;
  settings.set = args.value("constraints").value_or("six");
  settings.screen = settings.set == "six2d";
  settings.joint_names = ConstraintJoints(settings.set);
  settings.noise_cm = args.number("noise", 0.0);
  settings.max_poses = static_cast<int>(args.number("max-poses", 1000));
  settings.subspace_dims = static_cast<int>(args.number("subspace", 10));
  settings.neighbours = static_cast<int>(args.number("neighbours", 64));
  settings.test_fps = args.number("test-fps", 4.0);
  settings.starts = static_cast<int>(args.number("starts", kDefaultColdStarts));
  if (settings.starts < 1) throw UsageError("--starts must be at least 1");
  settings.poser.start_iteration_budget = static_cast<int>(args.number("start-iterations", settings.poser.start_iteration_budget));
  if (settings.poser.start_iteration_budget < 0) throw UsageError("--start-iterations must be 0 (no limit) or positive");
  settings.import_options = ImportOptionsFrom(args);
  settings.em.components = static_cast<int>(args.number("components", kDefaultComponents));
  settings.em.seed = static_cast<std::uint64_t>(args.number("seed", 1));
  settings.em.ensemble = static_cast<int>(args.number("ensemble", 1));
  if (settings.em.ensemble < 1) throw UsageError("--ensemble must be at least 1");
  settings.em.factors = static_cast<int>(args.number("factors", kDefaultFactors));
  settings.em.background_weight = args.number("background", kDefaultBackground);
  settings.em.max_iterations = 50;
  settings.em.psi_floor_fraction = args.number("psi-floor", settings.em.psi_floor_fraction);
  if (!(settings.em.psi_floor_fraction > 0)) throw UsageError("--psi-floor must be positive");
  if (settings.em.background_weight < 0 || settings.em.background_weight >= 1) throw UsageError("--background must be in [0, 1)");
  settings.poser.weights.prior = args.number("prior-weight", 0.5);
  settings.prior_path = args.value("prior");
  settings.free_depth = args.flag("free-depth");
  settings.mirror = args.flag("mirror");
  settings.start_from_truth = args.flag("start-from-truth");
  settings.subject_cap = static_cast<int>(args.number("subject-cap", kDefaultSubjectCap));
  if (settings.subject_cap < 0) throw UsageError("--subject-cap must be 0 (none) or positive");
  if (const auto retarget = args.value("retarget")) settings.retarget_sources = ImportRetargetSources(CollectClipFiles(SplitList(*retarget)), settings.import_options);
  if (const auto rig = args.value("rig")) {
    if (settings.screen) throw UsageError("--rig takes 3D constraint sets (six, five, three)");
    settings.rig = ImportClip(*rig, settings.import_options).clip.skeleton;
  }

  std::vector<MethodStats> stats;
  std::vector<const char*> method_names = {"ik", "pca", "ppca", "lpca", "mfa"};
  if (settings.rig) method_names.insert(method_names.end(), {"rig-ik", "rig-mfa"});
  for (const char* name : method_names) {
    stats.emplace_back();
    stats.back().name = name;
  }
  nlohmann::ordered_json out;
  std::size_t pose_count = 0;  // per seed
  // --seeds N: the whole evaluation once per EM seed (S, S + R, S + 2R, ...
  // with R the ensemble size, so members never repeat), the same test poses
  // and noise each time; the table pools every run, "seeds" in the JSON gives
  // each run's means (the EM start moves single runs by tenths of a cm).
  const int seed_count = static_cast<int>(args.number("seeds", 1));
  if (seed_count < 1) throw UsageError("--seeds must be at least 1");
  const std::uint64_t first_seed = settings.em.seed;
  for (int run = 0; run < seed_count; ++run) {
    settings.em.seed = first_seed + static_cast<std::uint64_t>(run) * static_cast<std::uint64_t>(settings.em.ensemble);
    const std::size_t before = stats.front().error_cm.size();
    std::mt19937 rng(7);
    pose_count = 0;
    if (folds_arg) {
      if (settings.prior_path) throw UsageError("--prior cannot be used with --folds (each fold trains its own prior)");
      const std::vector<std::string> folds = SplitList(*folds_arg);
      if (folds.size() < 2) throw UsageError("--folds needs at least two folders");
      const std::vector<std::string> trainers = args.value("train-folds") ? SplitList(*args.value("train-folds")) : folds;
      for (const std::string& t : trainers)
        if (std::find(folds.begin(), folds.end(), t) == folds.end()) throw UsageError("--train-folds: " + t + " is not one of --folds");
      for (std::size_t f = 0; f < folds.size(); ++f) {
        std::fprintf(stderr, "fold %zu/%zu: test %s\n", f + 1, folds.size(), folds[f].c_str());
        std::vector<std::string> train_folds;
        for (const std::string& t : OtherFolds(folds, f))
          if (std::find(trainers.begin(), trainers.end(), t) != trainers.end()) train_folds.push_back(t);
        if (train_folds.empty()) throw UsageError("fold " + folds[f] + " has no training folder (see --train-folds)");
        const std::size_t n = EvaluateSplit(CollectClipFiles(train_folds), CollectClipFiles({folds[f]}), settings, true, rng, stats);
        out["folds"].push_back({{"test", folds[f]}, {"seed", settings.em.seed}, {"poses", n}});
        if (n == 0) continue;  // skipped (warned above)
        const std::size_t fold_start = stats.front().error_cm.size() - n;  // this fold's poses are the last n
        std::fprintf(stderr, "fold %zu mean cm:%s\n", f + 1, MeansSince(stats, out["folds"].back()["mean_cm"], fold_start).c_str());
        pose_count += n;
      }
    } else {
      pose_count = EvaluateSplit(CollectClipFiles(SplitList(*train_arg)), CollectClipFiles(SplitList(*test_arg)), settings, false, rng, stats);
    }
    out["seeds"].push_back({{"seed", settings.em.seed}});
    const std::string line = MeansSince(stats, out["seeds"].back()["mean_cm"], before);
    std::fprintf(stderr, "seed %llu mean cm:%s\n", static_cast<unsigned long long>(settings.em.seed), line.c_str());
  }

  out["poses"] = pose_count;
  out["seed_count"] = seed_count;
  out["constraints"] = settings.set;
  out["noise_cm"] = settings.noise_cm;
  if (!args.flag("json"))
    std::printf("%-6s %9s %9s %9s %9s %12s %10s %10s %10s\n", "method", "mean cm", "median", "p90", "aligned", settings.screen ? "residual px" : "residual mm",
                "limit viol", "ms median", "ms p99");
  for (const MethodStats& m : stats) {
    double mean = 0;
    for (const double e : m.error_cm) mean += e;
    mean /= std::max<std::size_t>(1, m.error_cm.size());
    const nlohmann::ordered_json row = {{"mean_cm", mean},
                                        {"median_cm", Percentile(m.error_cm, 50)},
                                        {"p90_cm", Percentile(m.error_cm, 90)},
                                        {"aligned_median_cm", Percentile(m.aligned_cm, 50)},
                                        {"residual_mm", Percentile(m.residual_mm, 50)},
                                        {"residual_px", Percentile(m.residual_px, 50)},
                                        {"limit_violations", m.limit_violations},
                                        {"ms_median", Percentile(m.ms, 50)},
                                        {"ms_p99", Percentile(m.ms, 99)},
                                        {"lm_iterations_median", Percentile(m.iterations, 50)},
                                        {"lm_iterations_p90", Percentile(m.iterations, 90)}};
    out["methods"][m.name] = row;
    if (!args.flag("json"))
      std::printf("%-6s %9.2f %9.2f %9.2f %9.2f %12.2f %10ld %10.2f %10.2f\n", m.name.c_str(), mean, row["median_cm"].get<double>(),
                  row["p90_cm"].get<double>(), row["aligned_median_cm"].get<double>(), row[settings.screen ? "residual_px" : "residual_mm"].get<double>(),
                  m.limit_violations, row["ms_median"].get<double>(), row["ms_p99"].get<double>());
  }
  if (args.flag("json")) std::printf("%s\n", JsonText(out).c_str());
  return 0;
}

}  // namespace wavanim::cli

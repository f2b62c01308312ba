// wavanim-drag: a scripted drag with the MAP poser, as an editor would run it.
// The left hand is dragged 1 cm per step; after --steps steps the right foot
// is pinned where it is and the hand moves on for --pin-steps more. Each step
// is a warm solve from the previous pose (after one settling solve that takes
// the start pose to the prior's best pose for the hand). Prints per step the solve time, the
// hand's constraint miss and the largest joint jump since the previous step
// (a stable poser does not pop), then a summary.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "wavanim/bake/default_assets.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/ik/poser.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/pose_prior/prior_asset.h"

namespace {

struct Options {
  int steps = 100, pin_steps = 50;
  std::string prior_path, skeleton_path;
  double prior_weight = 1.0;
  bool quiet = false;
  bool builtin = false;  // --builtin: the built-in walk even when a default prior is installed
};

int Usage() {
  std::fprintf(stderr,
               "usage: wavanim-drag [--steps N] [--pin-steps M] [--skeleton CLIP --prior P.wprior | --builtin] [--prior-weight W] [--quiet]\n"
               "Without --skeleton: the default prior on the skeleton it was trained on, at rest (docs/poser.md#default-prior),\n"
               "or, with --builtin or when none is installed, the built-in walk and a prior trained on it.\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wavanim;
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--steps" && (v = next())) o.steps = std::atoi(v);
    else if (a == "--pin-steps" && (v = next())) o.pin_steps = std::atoi(v);
    else if (a == "--prior" && (v = next())) o.prior_path = v;
    else if (a == "--skeleton" && (v = next())) o.skeleton_path = v;
    else if (a == "--prior-weight" && (v = next())) o.prior_weight = std::atof(v);
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--builtin") o.builtin = true;
    else return Usage();
  }
  if (o.steps < 1 || o.pin_steps < 0 || o.skeleton_path.empty() != o.prior_path.empty()) return Usage();
  try {
    ImportedClip clip;
    std::shared_ptr<const PriorAsset> prior;
    const auto default_prior = o.skeleton_path.empty() && !o.builtin ? DefaultPriorPath() : std::nullopt;
    if (default_prior) {
      // The default prior's own skeleton, at rest.
      prior = std::make_shared<PriorAsset>(ReadPriorAssetFile(default_prior->string()));
      auto skeleton = std::make_shared<Skeleton>();
      if (!PriorSkeleton(*prior, skeleton.get())) throw Error(default_prior->string() + ": the prior holds no training skeleton");
      clip.clip.skeleton = skeleton;
      clip.clip.Allocate(1);
      for (int c = 0; c < skeleton->channel_count(); ++c) {  // the rest pose: Euler angles 0, translations at rest
        const Channel& ch = skeleton->channels[static_cast<std::size_t>(c)];
        if (IsTranslation(ch.type)) clip.clip.channel(c)[0] = skeleton->joints[static_cast<std::size_t>(ch.joint)].rest.translation[ChannelComponent(ch.type)];
      }
      if (!o.quiet) std::printf("default prior %s on its training skeleton\n", default_prior->c_str());
    } else if (o.skeleton_path.empty()) {
      clip = MakeSyntheticWalk({.frames = 1200});
      const PoseSet set = ExtractPoses({&clip.clip});
      EmOptions em;
      em.components = 3;
      em.factors = 2;
      em.max_iterations = 20;
      // Limits: the walk's own range widened by 0.5 rad, so the arm can leave it.
      prior = std::make_shared<PriorAsset>(MakePriorAsset(set, TrainMfa(set.poses, em).model, 0.0, 0.5));
    } else {
      clip = ImportClip(o.skeleton_path);
      prior = std::make_shared<PriorAsset>(ReadPriorAssetFile(o.prior_path));
    }
    const Skeleton& s = *clip.clip.skeleton;
    auto find = [&](std::initializer_list<const char*> names) {
      for (const char* n : names)
        if (const int j = s.FindJoint(n); j >= 0) return j;
      throw Error("the skeleton has no joint named like a hand or foot");
    };
    const int hand = find({"LeftHand", "lhand", "lHand"}), foot = find({"RightFoot", "rfoot", "rFoot"});
    std::vector<float> pose = clip.clip.FrameValues(0);

    Poser poser(clip.clip.skeleton, prior);
    PoserOptions options;
    options.weights.prior = o.prior_weight;
    options.lm.max_iterations = 20;
    options.lm.energy_tolerance = 1e-6;  // interactive: stop once a step gains less than a millionth
    FkJacobian fk(s);
    fk.SetPose(pose);
    Constraint drag;
    drag.type = ConstraintType::kPoint;
    drag.a.joint = hand;
    drag.target = fk.PointPosition(hand);
    // Settle: one solve with the hand where it is, so the start pose is the
    // prior's best pose for it; the drag's jumps are measured from there.
    poser.SetConstraints({drag});
    std::vector<glm::dvec3> previous(s.joints.size());
    for (int j = 0; j < s.joint_count(); ++j) previous[j] = fk.PointPosition(j);
    pose = poser.Solve(pose, options).values;
    fk.SetPose(pose);
    double settle = 0.0;
    for (int j = 0; j < s.joint_count(); ++j) {
      settle = std::max(settle, 100.0 * glm::length(fk.PointPosition(j) - previous[j]));
      previous[j] = fk.PointPosition(j);
    }
    if (!o.quiet) std::printf("settled the start pose into the prior: largest joint move %.2f cm\n", settle);
    std::vector<double> times;
    double worst_jump = 0.0, worst_miss = 0.0;
    std::vector<Constraint> constraints = {drag};
    if (!o.quiet) std::printf("%5s %9s %6s %12s %14s\n", "step", "ms", "LM it", "hand miss mm", "max jump cm");
    for (int step = 0; step < o.steps + o.pin_steps; ++step) {
      if (step == o.steps) {  // pin the foot where it is now
        Constraint pin;
        pin.type = ConstraintType::kFixed;
        pin.a.joint = foot;
        pin.target = previous[foot];
        constraints.push_back(pin);
      }
      constraints[0].target.x += 0.01;  // 1 cm per step
      const auto t0 = std::chrono::steady_clock::now();
      poser.SetConstraints(constraints);
      const PoseSolution sol = poser.Solve(pose, options);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      pose = sol.values;
      fk.SetPose(pose);
      double jump = 0.0;
      for (int j = 0; j < s.joint_count(); ++j) {
        const glm::dvec3 p = fk.PointPosition(j);
        jump = std::max(jump, 100.0 * glm::length(p - previous[j]));
        previous[j] = p;
      }
      const double miss = 1000.0 * glm::length(fk.PointPosition(hand) - constraints[0].target);
      times.push_back(ms);
      worst_jump = std::max(worst_jump, jump);
      worst_miss = std::max(worst_miss, miss);
      if (!o.quiet) std::printf("%5d %9.3f %6d %12.3f %14.3f%s\n", step, ms, sol.lm.iterations, miss, jump, step == o.steps ? "  (foot pinned)" : "");
    }
    std::sort(times.begin(), times.end());
    std::printf("%zu steps: %.3f ms median, %.3f ms p99 per warm solve; largest hand miss %.2f mm; largest per-step joint jump %.2f cm\n",
                times.size(), times[times.size() / 2], times[std::min(times.size() - 1, times.size() * 99 / 100)], worst_miss, worst_jump);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavanim-drag: %s\n", e.what());
    return 1;
  }
}

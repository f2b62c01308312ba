// wavanim train-prior: pose vectors from clips -> MFA by EM -> .wprior.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "pose_inputs.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/pose_prior/prior_asset.h"

namespace wavanim::cli {

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

int TrainPrior(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert({"output", "components", "factors", "fps", "iterations", "seed", "threads", "report", "psi-floor", "background", "retarget", "ensemble",
                 "training-skeleton", "subject-cap", "limit-margin"});
  const Arguments args(argv, valued, {"cv", "quiet", "mirror", "no-held-out"});
  if (args.help()) {
    std::printf(
        "usage: wavanim train-prior INPUTS... -o OUT.wprior [--components K] [--factors q] [--background W]\n"
        "                           [--fps F] [--iterations N] [--seed S] [--threads T] [--psi-floor F]\n"
        "                           [--training-skeleton FILE] [--subject-cap N] [--mirror] [--retarget DIR[,DIR...]]\n"
        "                           [--ensemble R] [--cv | --no-held-out] [--limit-margin RAD] [--report FILE.json]\n\n"
        "Trains a Mixture of Factor Analyzers pose prior (docs/pose_prior.md). INPUTS are clip files or\n"
        "folders (every clip file below them: .amc, .bvh, .glb, .fbx, ...), of any skeletons: the prior is\n"
        "of one skeleton layout (--training-skeleton FILE's, else the layout of the most subjects), and\n"
        "clips of others are retargeted onto it, the joints their skeleton lacks marginalised, not zero-filled\n"
        "(docs/pose_prior.md#mixed-sources). Each clip's folder is its subject; with three or more subjects\n"
        "every 5th subject (at least one) is held out, else every 5th clip: the model is trained on the\n"
        "others and the report gives both log-likelihoods per pose on the held-out poses, the MFA's and the\n"
        "single-Gaussian baseline's. --cv first scores a grid of K and q on the held-out poses and trains\n"
        "the best; --no-held-out trains on every input (an asset to ship; no held-out scores).\n"
        "--subject-cap N: at most N training poses per subject (default 3000, 0: all), so that one\n"
        "long-recorded person does not outweigh the others. --fps F: poses taken per second of each clip\n"
        "(default 30). --psi-floor F: each psi_i is at least F times the data's variance of DOF i (default\n"
        "0.001). --background W: one factor analyzer of all poses as a component of weight W (the others\n"
        "scaled by 1 - W), so that poses unlike every cluster keep the global density\n"
        "(docs/pose_prior.md#background; 0: the paper's MFA). --mirror: train on the training clips and their\n"
        "left/right mirror images (docs/pose_prior.md#mirror). --retarget: also train on these clips, never\n"
        "held out. --ensemble R: average R mixtures trained from seeds S, S+1, ... into one of R K components\n"
        "(docs/pose_prior.md#ensemble). --limit-margin RAD: each DOF may leave the data's range (its 0.5th to 99.5th\n"
        "percentile) by RAD radians in the poser (default 0; a prior of a few clips that an editor poses beyond them).\n"
        "Defaults: K = 10, q = 10, background 0.2 (the held-out-subject likelihood and the poser's error\n"
        "chose them: docs/pose_prior.md#defaults; the paper's K = 70, q = 5 without a background scores below\n"
        "a single Gaussian on new people), poses at 30 per second, 100 EM iterations, seed 1, all cores.\n\n%s",
        kImportOptionsHelp);
    return 0;
  }
  if (args.positional().empty()) throw UsageError("expected INPUTS");
  const auto output = args.value("output");
  if (!output) throw UsageError("missing -o OUT.wprior");
  EmOptions options;
  options.components = static_cast<int>(args.number("components", kDefaultComponents));
  options.factors = static_cast<int>(args.number("factors", kDefaultFactors));
  options.max_iterations = static_cast<int>(args.number("iterations", 100));
  options.seed = static_cast<std::uint64_t>(args.number("seed", 1));
  options.threads = static_cast<int>(args.number("threads", 0));
  options.psi_floor_fraction = args.number("psi-floor", options.psi_floor_fraction);
  if (!(options.psi_floor_fraction > 0)) throw UsageError("--psi-floor must be positive");
  options.background_weight = args.number("background", kDefaultBackground);
  options.ensemble = static_cast<int>(args.number("ensemble", 1));
  if (options.ensemble < 1) throw UsageError("--ensemble must be at least 1");
  if (!(options.background_weight >= 0 && options.background_weight < 1)) throw UsageError("--background must be in [0, 1)");
  if (options.components < 1 || options.factors < 0 || options.max_iterations < 1) throw UsageError("bad --components, --factors or --iterations");
  PoseSetOptions pose_options;
  pose_options.sample_rate = args.number("fps", 30.0);
  if (!(pose_options.sample_rate > 0)) throw UsageError("--fps must be positive");
  const bool quiet = args.flag("quiet");
  const int subject_cap = static_cast<int>(args.number("subject-cap", kDefaultSubjectCap));
  if (subject_cap < 0) throw UsageError("--subject-cap must be 0 (none) or positive");

  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> files = CollectClipFiles(args.positional());
  const PoseInputs inputs =
      LoadPoseInputs(files, ImportOptionsFrom(args), nullptr, OtherLayouts::kRetarget, args.value("training-skeleton").value_or(""));
  for (const std::string& s : inputs.skipped) std::fprintf(stderr, "warning: skipped %s\n", s.c_str());
  // Held out: whole subjects when there are three or more (every 5th, at
  // least one), so that the scores are those of people the prior never saw;
  // else every 5th clip.
  std::vector<std::string> subjects;
  for (const std::string& s : inputs.subject_of_clip)
    if (std::find(subjects.begin(), subjects.end(), s) == subjects.end()) subjects.push_back(s);
  const bool hold_out = !args.flag("no-held-out");
  if (!hold_out && args.flag("cv")) throw UsageError("--cv needs held-out poses (drop --no-held-out)");
  std::vector<std::string> held_subjects;
  if (hold_out && subjects.size() >= 3)
    for (std::size_t i = 0; i < subjects.size(); ++i)
      if (i % 5 == 4 || (subjects.size() < 5 && i + 1 == subjects.size())) held_subjects.push_back(subjects[i]);
  std::vector<int> train_clips, held_clips;
  for (int i = 0; i < static_cast<int>(inputs.clips.size()); ++i) {
    const bool held = !hold_out ? false
                      : subjects.size() >= 3
                          ? std::find(held_subjects.begin(), held_subjects.end(), inputs.subject_of_clip[static_cast<std::size_t>(i)]) != held_subjects.end()
                          : inputs.clips.size() >= 5 && i % 5 == 4;
    (held ? held_clips : train_clips).push_back(i);
  }
  TrainingClips training = SelectClips(inputs, train_clips);
  if (const auto retarget = args.value("retarget"))
    AddRetargetedClips(ImportRetargetSources(CollectClipFiles(SplitList(*retarget)), ImportOptionsFrom(args)), inputs.reference, training);
  if (args.flag("mirror")) AddMirrorImages(training);
  const PoseSet train = TrainingPoses(training, pose_options, subject_cap);
  RequireEveryDofMeasured(train);
  std::optional<PoseSet> held;
  if (!held_clips.empty()) held = TrainingPoses(SelectClips(inputs, held_clips), pose_options, 0);
  std::fprintf(stderr, "%zu clips (%d retargeted onto the skeleton of %s; %zu held out%s), %lld training poses of %d DOFs%s, %lld held-out poses; loaded in %.1f s\n",
               inputs.clips.size(), inputs.retargeted, inputs.reference->joints.empty() ? "-" : inputs.files.front().c_str(), held_clips.size(),
               held_subjects.empty() ? "" : (", subjects " + JoinNames(held_subjects)).c_str(), static_cast<long long>(train.poses.cols()),
               train.layout.size(), train.measured.complete() ? "" : " (some unmeasured)", held ? static_cast<long long>(held->poses.cols()) : 0LL,
               Seconds(start));

  nlohmann::ordered_json report;
  report["inputs"] = inputs.files;
  report["skipped"] = inputs.skipped;
  report["dimension"] = train.layout.size();
  report["training_poses"] = train.poses.cols();
  report["held_out_poses"] = held ? held->poses.cols() : 0;

  if (args.flag("cv")) {
    if (!held) throw Error("--cv needs held-out poses: three or more subjects (folders), or at least 5 clips");
    nlohmann::ordered_json table = nlohmann::ordered_json::array();
    double best = -1e300;
    std::fprintf(stderr, "\n%6s %4s %14s %14s %8s\n", "K", "q", "train ll/pose", "held ll/pose", "seconds");
    for (const int K : {1, 5, 10, 20, 40, 70}) {
      for (const int q : {2, 5, 8, 10}) {
        if (q >= train.layout.size() || train.poses.cols() < K * (q + 2)) continue;
        EmOptions grid = options;
        grid.components = K;
        grid.factors = q;
        grid.max_iterations = std::min(options.max_iterations, 50);
        const auto t = std::chrono::steady_clock::now();
        const EmResult r = TrainMfa(train.poses, train.measured, grid);
        const double train_ll = MeanLogLikelihood(r.model, train.poses, train.measured, options.threads);
        const double held_ll = MeanLogLikelihood(r.model, held->poses, held->measured, options.threads);
        std::fprintf(stderr, "%6d %4d %14.3f %14.3f %8.1f\n", K, q, train_ll, held_ll, Seconds(t));
        table.push_back({{"components", K}, {"factors", q}, {"train_log_likelihood", train_ll}, {"held_out_log_likelihood", held_ll}});
        if (held_ll > best && !args.value("components")) best = held_ll, options.components = K, options.factors = q;
      }
    }
    report["cv"] = table;
    std::fprintf(stderr, "chosen: K = %d, q = %d\n\n", options.components, options.factors);
  }

  if (train.poses.cols() < options.components * (options.factors + 2))
    throw Error(std::to_string(train.poses.cols()) + " training poses are too few for K = " + std::to_string(options.components) +
                ", q = " + std::to_string(options.factors) + " (pass smaller --components)");
  if (!quiet)
    options.progress = [](const EmIteration& it) {
      std::fprintf(stderr, "iteration %3d: log-likelihood %.4f per pose, %.2f s%s\n", it.iteration, it.mean_log_likelihood, it.seconds,
                   it.reseeded ? " (re-seeded components)" : "");
    };
  const auto train_start = std::chrono::steady_clock::now();
  const EmResult result = TrainMfa(train.poses, train.measured, options);
  const double train_seconds = Seconds(train_start);

  const double margin = args.number("limit-margin", 0.0);
  if (!(margin >= 0.0) || margin > 3.2) throw UsageError("--limit-margin must be in [0, 3.2] radians");
  PriorAsset asset = MakePriorAsset(train, result.model, 0.5, margin);
  asset.gaussian = GaussianPrior::Fit(train.poses, train.measured, VarianceFloor(train.poses, train.measured, options));
  // The training skeleton, so that `wavanim pose` can serve other rigs through retargeting.
  asset.skeleton_section = WriteSkeletonSection(*inputs.reference, inputs.clips.front().source.unit_in_metres);
  OutputSet outputs;  // the prior and its report, or neither
  outputs.Add(*output, WritePriorAsset(asset));

  report["components"] = options.components;
  report["factors"] = options.factors;
  report["background_weight"] = options.background_weight;
  report["iterations"] = result.history.size();
  report["converged"] = result.converged;
  report["train_seconds"] = train_seconds;
  report["train_log_likelihood"] = MeanLogLikelihood(result.model, train.poses, train.measured, options.threads);
  report["train_log_likelihood_gaussian"] = asset.gaussian->LogDensity(train.poses, train.measured).mean();
  if (held) {
    report["held_out_subjects"] = held_subjects;
    report["held_out_log_likelihood"] = MeanLogLikelihood(result.model, held->poses, held->measured, options.threads);
    report["held_out_log_likelihood_gaussian"] = asset.gaussian->LogDensity(held->poses, held->measured).mean();
  }
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const EmIteration& it : result.history) history.push_back({{"log_likelihood", it.mean_log_likelihood}, {"seconds", it.seconds}});
  report["history"] = history;
  std::fprintf(stderr, "trained K = %d, q = %d in %.1f s (%zu iterations%s): train %.3f, held-out %s per pose (single Gaussian %s); wrote %s\n",
               options.components, options.factors, train_seconds, result.history.size(), result.converged ? ", converged" : "",
               report["train_log_likelihood"].get<double>(),
               held ? std::to_string(report["held_out_log_likelihood"].get<double>()).c_str() : "-",
               held ? std::to_string(report["held_out_log_likelihood_gaussian"].get<double>()).c_str() : "-", output->c_str());
  if (const auto path = args.value("report")) outputs.Add(*path, JsonText(report) + "\n");
  outputs.Commit();
  return 0;
}

}  // namespace wavanim::cli

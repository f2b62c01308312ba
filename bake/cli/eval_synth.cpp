// wavanim eval-synth: every synthesis method trained on some subjects' clips
// and tested on others', with sensors simulated on both (independent noise).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cctype>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "pose_inputs.h"
#include "synthesis_inputs.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/synthesis/motion_synthesizer.h"
#include "wavanim/synthesis/synthesis_asset.h"
#include "wavanim/synthesis/synthesis_metrics.h"

namespace wavanim::cli {

namespace {

struct MethodResult {
  std::vector<SynthesisErrors> clips;
  std::vector<double> frame_ns;
  std::size_t bytes = 0;
  double train_seconds = 0.0, fusion_weight = 1.0, smoothing = 0.0, gravity = 0.0;
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

nlohmann::ordered_json ErrorsJson(const SynthesisErrors& e) {
  return {{"normalised_rms", e.normalised_rms}, {"angle_deg", e.angle_deg}, {"position_cm", e.position_cm},
          {"position_root_aligned_cm", e.position_aligned_cm}, {"jerk", e.jerk}, {"truth_jerk", e.truth_jerk},
          {"jitter", e.truth_jerk > 0.0 ? e.jerk / e.truth_jerk : 0.0}, {"frames", e.frames}};
}

nlohmann::ordered_json ResultJson(const MethodResult& r) {
  nlohmann::ordered_json j = ErrorsJson(PoolErrors(r.clips));
  j["us_per_frame_median"] = Percentile(r.frame_ns, 50.0) * 1e-3;
  j["us_per_frame_p99"] = Percentile(r.frame_ns, 99.0) * 1e-3;
  j["model_bytes"] = r.bytes;
  j["train_seconds"] = r.train_seconds;
  j["fusion_weight"] = r.fusion_weight;
  j["smoothing_s"] = r.smoothing;
  j["gravity_weight"] = r.gravity;
  return j;
}

// The kind of motion a clip holds, from words in its file name (HDM05 and
// CMU names: "HDM_bd_kickLFront1Reps_001_120.amc", "md_walk.amc"); numbered
// trials without a word are "unlabelled". docs/synthesis.md#motion-types.
std::string MotionType(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  struct Type {
    const char* type;
    std::vector<const char*> words;
  };
  static const std::vector<Type> kTypes = {
      {"martial arts", {"kick", "punch", "hit", "karate", "box"}},
      {"dance", {"dance", "salsa", "md_", "pirouette", "arabesque"}},
      {"sports and exercise", {"squat", "elbowtoknee", "jumpingjack", "rotatearms", "throw", "basketball", "cartwheel", "skier", "golf", "tennis"}},
      {"locomotion", {"walk", "run", "jog", "hop", "sneak", "skip", "shuffle", "stairs", "turn"}},
      {"everyday", {"deposit", "grab", "lie", "sit", "stand", "pick"}},
  };
  for (const Type& t : kTypes)
    for (const char* w : t.words)
      if (name.find(w) != std::string::npos) return t.type;
  return "unlabelled";
}

const std::vector<std::string> kAllMethods = {"lle", "pca", "nearest", "linear", "experts", "knn"};

// One split: every method trained on `train_files`, tested on `test_files`.
using ByType = std::map<std::string, std::map<std::string, std::vector<SynthesisErrors>>>;  // type -> method -> clips

void EvaluateSplit(const Arguments& args, const std::vector<std::string>& methods, const std::vector<std::string>& train_files,
                   const std::vector<std::string>& test_files, std::map<std::string, MethodResult>& fold, std::map<std::string, MethodResult>& pooled,
                   ByType& by_type) {
  const auto start = std::chrono::steady_clock::now();
  std::shared_ptr<const Skeleton> skeleton;
  const std::vector<ImportedClip> train_clips = LoadClipsOnto(train_files, ImportOptionsFrom(args), skeleton);
  const std::vector<ImportedClip> test_clips = LoadClipsOnto(test_files, ImportOptionsFrom(args), skeleton);
  const SensorLayout layout = SensorLayoutFrom(args, *skeleton);
  const SynthesisPoseLayout pose_layout = SynthesisPoseLayout::FromSkeleton(*skeleton);
  const DeviceModel train_device = DeviceModelFrom(args);
  DeviceModel test_device = train_device;
  test_device.seed = train_device.seed + 1000003;  // independent noise on the test sensors
  std::vector<SynthesisSequence> train;
  for (std::size_t i = 0; i < train_clips.size(); ++i) train.push_back(SimulateClip(train_clips[i].clip, layout, train_device, pose_layout, i).sequence);
  std::vector<SimulatedClip> test;
  for (std::size_t i = 0; i < test_clips.size(); ++i) test.push_back(SimulateClip(test_clips[i].clip, layout, test_device, pose_layout, i));
  std::fprintf(stderr, "  %zu training clips, %zu test clips, simulated in %.1f s\n", train.size(), test.size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  const double root_height = MeanRootHeight(train_clips);
  // The reference row: the training poses' mean, whatever the sensors read.
  {
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(pose_layout.size());
    Eigen::Index frames = 0;
    for (const SynthesisSequence& s : train) mean += s.poses.rowwise().sum(), frames += s.poses.cols();
    mean /= static_cast<double>(std::max<Eigen::Index>(1, frames));
    NormalizePose(mean);
    MethodResult& r = fold["mean-pose"];
    for (std::size_t i = 0; i < test.size(); ++i) {
      r.clips.push_back(MeasureSynthesis(test_clips[i].clip, test[i].frames, pose_layout, mean.replicate(1, test[i].sequence.poses.cols()), train_device.output_rate));
      by_type[MotionType(test_files[i])]["mean-pose"].push_back(r.clips.back());
    }
    MethodResult& p = pooled["mean-pose"];
    p.clips.insert(p.clips.end(), r.clips.begin(), r.clips.end());
    const SynthesisErrors e = PoolErrors(r.clips);
    std::fprintf(stderr, "  %-9s nRMS %.4f  angle %5.2f deg  position %5.2f cm (root-aligned %5.2f)\n", "mean-pose", e.normalised_rms, e.angle_deg,
                 e.position_cm, e.position_aligned_cm);
  }
  const SynthesisTrainingOptions shared = SynthesisTrainingOptionsFrom(args);
  for (const std::string& name : methods) {
    SynthesisTrainingOptions options = shared;
    SetSynthesisMethod(name, options);
    const auto t = std::chrono::steady_clock::now();
    const SynthesisModel model = TrainSynthesisModel(train, layout, train_device.output_rate, skeleton, pose_layout, root_height, options);
    MethodResult& r = fold[name];
    r.train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    r.bytes = WriteSynthesisAsset(model).size();
    r.fusion_weight = model.detect_weight;
    r.smoothing = model.smoothing_seconds;
    r.gravity = model.gravity_weight;
    MotionSynthesizer synth(model);
    for (std::size_t i = 0; i < test.size(); ++i) {
      const Eigen::MatrixXd& sensors = test[i].sequence.sensors;
      Eigen::MatrixXd poses(model.pose_size(), sensors.cols());
      Eigen::VectorXf frame(sensors.rows());
      synth.Reset();
      for (Eigen::Index f = 0; f < sensors.cols(); ++f) {
        frame = sensors.col(f).cast<float>();
        const auto t0 = std::chrono::steady_clock::now();
        const std::span<const double> pose = synth.Push({frame.data(), static_cast<std::size_t>(frame.size())});
        r.frame_ns.push_back(static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count()));
        poses.col(f) = Eigen::Map<const Eigen::VectorXd>(pose.data(), model.pose_size());
      }
      r.clips.push_back(MeasureSynthesis(test_clips[i].clip, test[i].frames, pose_layout, poses, model.rate));
      by_type[MotionType(test_files[i])][name].push_back(r.clips.back());
    }
    MethodResult& p = pooled[name];
    p.clips.insert(p.clips.end(), r.clips.begin(), r.clips.end());
    p.frame_ns.insert(p.frame_ns.end(), r.frame_ns.begin(), r.frame_ns.end());
    p.bytes = std::max(p.bytes, r.bytes);
    p.train_seconds += r.train_seconds;
    p.fusion_weight = r.fusion_weight;
    p.smoothing = r.smoothing;
    p.gravity = r.gravity;
    const SynthesisErrors e = PoolErrors(r.clips);
    std::fprintf(stderr, "  %-9s nRMS %.4f  angle %5.2f deg  position %5.2f cm (root-aligned %5.2f)  jitter %.2f  %6.1f us/frame  trained %.1f s (fusion %.2f, smoothing %.3f s, gravity %.2f)\n",
                 name.c_str(), e.normalised_rms, e.angle_deg, e.position_cm, e.position_aligned_cm, e.truth_jerk > 0 ? e.jerk / e.truth_jerk : 0.0,
                 Percentile(r.frame_ns, 50.0) * 1e-3, r.train_seconds, r.fusion_weight, r.smoothing, r.gravity);
  }
}

}  // namespace

int EvalSynth(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert(kSensorOptionNames.begin(), kSensorOptionNames.end());
  valued.insert(kSynthesisMethodOptionNames.begin(), kSynthesisMethodOptionNames.end());
  valued.insert({"train", "test", "folds", "extra", "methods", "report"});
  const Arguments args(argv, valued, {"json"});
  if (args.help()) {
    std::printf(
        "usage: wavanim eval-synth (--train DIR[,DIR...] --test DIR[,DIR...] | --folds DIR,DIR[,DIR...])\n"
        "                          [--methods lle,pca,nearest,linear,experts,knn] [sensor options] [model options]\n"
        "                          [--json] [--report R.json]\n\n"
        "Trains each method on the training clips and synthesizes the test clips from their simulated sensors\n"
        "(the test sensors with another noise seed), as a stream, one frame at a time. --folds: leave one folder\n"
        "(subject) out in turn; --extra DIR[,DIR...]: clips added to every training set and never tested.\n"
        "Metrics (docs/synthesis.md#metrics): the paper's normalised RMS, joint angle error, joint position error\n"
        "with the root's tilt estimated and with the whole root rotation given, jitter (mean jerk against the\n"
        "truth's), microseconds per frame (median, p99), model bytes; pooled, per fold and per motion type.\n"
        "--json: the results on stdout.\n\n%s\n%s\n%s",
        kSynthesisMethodHelp, kSensorOptionsHelp, kImportOptionsHelp);
    return 0;
  }
  const auto train_arg = args.value("train"), test_arg = args.value("test"), folds_arg = args.value("folds");
  if (folds_arg ? (train_arg || test_arg) : (!train_arg || !test_arg)) throw UsageError("give either --train and --test, or --folds");
  std::vector<std::string> methods = args.value("methods") ? SplitList(*args.value("methods")) : kAllMethods;
  for (const std::string& m : methods)
    if (std::find(kAllMethods.begin(), kAllMethods.end(), m) == kAllMethods.end()) throw UsageError("--methods: unknown method '" + m + "'");
  SynthesisTrainingOptionsFrom(args);  // checks the model options before any work

  nlohmann::ordered_json out;
  out["methods"] = methods;
  out["folds"] = nlohmann::ordered_json::array();
  std::map<std::string, MethodResult> pooled;
  ByType by_type;
  const std::vector<std::string> extra = args.value("extra") ? CollectClipFiles(SplitList(*args.value("extra"))) : std::vector<std::string>{};
  auto with_extra = [&](std::vector<std::string> files) {
    files.insert(files.end(), extra.begin(), extra.end());
    return files;
  };
  auto record = [&](const std::string& test, const std::map<std::string, MethodResult>& fold) {
    nlohmann::ordered_json f;
    f["test"] = test;
    for (const std::string& m : methods) f["results"][m] = ResultJson(fold.at(m));
    f["results"]["mean-pose"] = ErrorsJson(PoolErrors(fold.at("mean-pose").clips));
    out["folds"].push_back(f);
  };
  if (folds_arg) {
    const std::vector<std::string> folds = SplitList(*folds_arg);
    if (folds.size() < 2) throw UsageError("--folds needs at least two folders");
    for (std::size_t f = 0; f < folds.size(); ++f) {
      std::fprintf(stderr, "fold %zu/%zu: test %s\n", f + 1, folds.size(), folds[f].c_str());
      std::map<std::string, MethodResult> fold;
      EvaluateSplit(args, methods, with_extra(CollectClipFiles(OtherFolds(folds, f))), CollectClipFiles({folds[f]}), fold, pooled, by_type);
      record(folds[f], fold);
    }
  } else {
    std::map<std::string, MethodResult> fold;
    EvaluateSplit(args, methods, with_extra(CollectClipFiles(SplitList(*train_arg))), CollectClipFiles(SplitList(*test_arg)), fold, pooled, by_type);
    record(*test_arg, fold);
  }
  std::fprintf(stderr, "\npooled over %zu test set(s):\n", out["folds"].size());
  out["pooled"]["mean-pose"] = ErrorsJson(PoolErrors(pooled["mean-pose"].clips));
  std::fprintf(stderr, "  %-8s nRMS %.4f  angle %5.2f deg  position %5.2f cm (root-aligned %5.2f)\n", "mean-pose",
               out["pooled"]["mean-pose"]["normalised_rms"].get<double>(), out["pooled"]["mean-pose"]["angle_deg"].get<double>(),
               out["pooled"]["mean-pose"]["position_cm"].get<double>(), out["pooled"]["mean-pose"]["position_root_aligned_cm"].get<double>());
  for (const std::string& m : methods) {
    out["pooled"][m] = ResultJson(pooled[m]);
    const auto& j = out["pooled"][m];
    std::fprintf(stderr, "  %-9s nRMS %.4f  angle %5.2f deg  position %5.2f cm (root-aligned %5.2f)  jitter %.2f  %.1f us/frame (p99 %.1f)  %zu bytes\n",
                 m.c_str(), j["normalised_rms"].get<double>(), j["angle_deg"].get<double>(), j["position_cm"].get<double>(),
                 j["position_root_aligned_cm"].get<double>(), j["jitter"].get<double>(), j["us_per_frame_median"].get<double>(),
                 j["us_per_frame_p99"].get<double>(), j["model_bytes"].get<std::size_t>());
  }
  std::fprintf(stderr, "\nposition cm by motion type (clips):\n");
  for (const auto& [type, results] : by_type) {
    std::string line = "  " + type + " (" + std::to_string(results.at("mean-pose").size()) + "):";
    for (const auto& [method, clips] : results) {
      const SynthesisErrors e = PoolErrors(clips);
      out["by_motion_type"][type][method] = ErrorsJson(e);
      out["by_motion_type"][type][method]["clips"] = clips.size();
      char cell[64];
      std::snprintf(cell, sizeof cell, " %s %.2f", method.c_str(), e.position_cm);
      line += cell;
    }
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  if (args.flag("json")) std::printf("%s\n", JsonText(out).c_str());
  if (const auto path = args.value("report")) WriteFileAtomically(*path, JsonText(out) + "\n");
  return 0;
}

}  // namespace wavanim::cli

// wavanim train-synth (clips -> simulated sensors -> a .wsynth model) and
// wavanim synthesize (sensor CSV + model -> a clip).
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "pose_inputs.h"
#include "synthesis_inputs.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/bake/export/export.h"
#include "wavanim/synthesis/synthesis_asset.h"

namespace wavanim::cli {

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int TrainSynth(const std::vector<std::string>& argv) {
  std::set<std::string> valued = kImportOptionNames;
  valued.insert(kSensorOptionNames.begin(), kSensorOptionNames.end());
  valued.insert(kSynthesisMethodOptionNames.begin(), kSynthesisMethodOptionNames.end());
  valued.insert({"output", "report"});
  const Arguments args(argv, valued, {});
  if (args.help()) {
    std::printf(
        "usage: wavanim train-synth INPUTS... -o M.wsynth [--method experts|lle|pca|linear|nearest] [sensor options]\n"
        "                           [--report R.json]\n\n"
        "Learns a sensor-to-pose model (docs/synthesis.md). INPUTS are clip files or folders (every .amc and .bvh\n"
        "below them); clips of another skeleton are retargeted onto the first clip's, which the model outputs.\n"
        "Sensors are simulated on every clip with the sensor options below.\n\n%s\n%s\n%s",
        kSynthesisMethodHelp, kSensorOptionsHelp, kImportOptionsHelp);
    return 0;
  }
  if (args.positional().empty()) throw UsageError("expected INPUTS");
  const auto output = args.value("output");
  if (!output) throw UsageError("missing -o M.wsynth");
  const SynthesisTrainingOptions options = SynthesisTrainingOptionsFrom(args);
  const auto start = std::chrono::steady_clock::now();
  std::shared_ptr<const Skeleton> skeleton;
  const std::vector<ImportedClip> clips = LoadClipsOnto(CollectClipFiles(args.positional()), ImportOptionsFrom(args), skeleton);
  const SensorLayout layout = SensorLayoutFrom(args, *skeleton);
  const SynthesisPoseLayout pose_layout = SynthesisPoseLayout::FromSkeleton(*skeleton);
  const DeviceModel device = DeviceModelFrom(args);
  std::vector<SynthesisSequence> sequences;
  long long frames = 0;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const ImportedClip& c = clips[i];
    sequences.push_back(SimulateClip(c.clip, layout, device, pose_layout, i).sequence);
    frames += sequences.back().sensors.cols();
  }
  std::fprintf(stderr, "%zu clips, %lld sensor frames of %d channels, poses of %d values; simulated in %.1f s\n", clips.size(), frames,
               layout.channel_count(), pose_layout.size(), Seconds(start));
  const auto train_start = std::chrono::steady_clock::now();
  const SynthesisModel model =
      TrainSynthesisModel(sequences, layout, device.output_rate, skeleton, pose_layout, MeanRootHeight(clips), options);
  const std::string bytes = WriteSynthesisAsset(model);
  OutputSet outputs;
  outputs.Add(*output, bytes);
  nlohmann::ordered_json report;
  report["method"] = SynthesisMethodName(model.method, model.embedding);
  report["clips"] = clips.size();
  report["frames"] = frames;
  report["channels"] = model.channels;
  report["rate"] = model.rate;
  report["fusion_weight"] = model.detect_weight;
  report["history"] = model.history;
  report["clusters"] = model.method == SynthesisMethod::kExperts ? model.experts.size() : model.clusters.size();
  report["train_seconds"] = Seconds(train_start);
  report["bytes"] = bytes.size();
  if (const auto path = args.value("report")) outputs.Add(*path, JsonText(report) + "\n");
  outputs.Commit();
  std::fprintf(stderr, "trained %s in %.1f s (fusion weight %.2f): %zu bytes -> %s\n", report["method"].get<std::string>().c_str(),
               report["train_seconds"].get<double>(), model.detect_weight, bytes.size(), output->c_str());
  return 0;
}

int Synthesize(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"model", "output"}, {});
  if (args.help()) {
    std::printf(
        "usage: wavanim synthesize S.csv --model M.wsynth -o OUT.bvh|.glb|.gltf\n\n"
        "Plays the sensor frames of S.csv (docs/synthesis.md#csv; the model's channels, found by name) through the\n"
        "model as a stream, one pose per frame, on the model's training skeleton. The root stands at the training\n"
        "data's mean height facing its rest direction (accelerometers do not observe heading or travel).\n");
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected exactly one S.csv");
  const auto model_path = args.value("model");
  const auto output = args.value("output");
  if (!model_path) throw UsageError("missing --model M.wsynth");
  if (!output) throw UsageError("missing -o OUT");
  const SynthesisModel model = ReadSynthesisAssetFile(*model_path);
  const SensorStream stream = ReadSensorCsv(args.positional()[0]);
  const Eigen::MatrixXd sensors = StreamMatrix(stream, model.channels, args.positional()[0]);
  const double rate = stream.frame_count() > 1 ? stream.rate() : model.rate;
  if (std::abs(rate / model.rate - 1.0) > 0.02)
    std::fprintf(stderr, "warning: %s runs at %.4g Hz, the model was trained at %.4g Hz\n", args.positional()[0].c_str(), rate, model.rate);
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXd poses = RunSynthesis(model, sensors);
  const double seconds = Seconds(start);
  ImportedClip out;
  out.clip = PosesToClip(model.skeleton, model.pose_layout, poses, rate, glm::dvec3(0.0, model.root_height, 0.0));
  out.source.unit_in_metres = 0.01;
  out.source.unit_name = "cm";
  for (const std::string& w : ExportClip(out, *output)) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::fprintf(stderr, "%d frames synthesized (%s) in %.3f s (%.1f us per frame) -> %s\n", stream.frame_count(),
               SynthesisMethodName(model.method, model.embedding), seconds, 1e6 * seconds / std::max(1, stream.frame_count()), output->c_str());
  return 0;
}

}  // namespace wavanim::cli

// wavanim-puppet: a character driven by body-worn sensors, as a game would
// run it. Sensor frames (a CSV, or simulated from a clip) stream through a
// .wsynth model one at a time; each pose goes through the runtime's
// local-to-model job; the per-frame cost is printed, and the joint position
// error against the clip the sensors came from when there is one.
//
//   wavanim-puppet                                  a built-in walk: simulated sensors, a model trained on other walks
//   wavanim-puppet --model M.wsynth --clip C.bvh     sensors simulated from C (another noise seed than training)
//   wavanim-puppet --model M.wsynth --sensors S.csv  recorded sensors
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "wavanim/base/error.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/synthesis/motion_synthesizer.h"
#include "wavanim/synthesis/sensor_simulation.h"
#include "wavanim/synthesis/synthesis_asset.h"
#include "wavanim/synthesis/synthesis_training.h"

namespace {

using namespace wavanim;

struct Options {
  std::string model, clip, sensors;
  int frames = -1;  // all
  bool quiet = false;
};

// A small model of our default method trained on synthetic walks of other
// speeds than the built-in clip's, so the example needs no files.
SynthesisModel BuiltInModel(const SensorLayout& layout, const std::shared_ptr<const Skeleton>& skeleton) {
  const SynthesisPoseLayout pose_layout = SynthesisPoseLayout::FromSkeleton(*skeleton);
  std::vector<SynthesisSequence> sequences;
  for (int i = 0; i < 6; ++i) {
    SyntheticWalkOptions o;
    o.frames = 360;
    o.speed = 0.8 + 0.2 * i;
    o.stride_frequency = 0.7 + 0.1 * i;
    const ImportedClip walk = MakeSyntheticWalk(o);
    DeviceModel device;
    device.seed = 100 + static_cast<std::uint64_t>(i);
    const SensorStream s = SimulateSensors(walk.clip, layout, device);
    SynthesisSequence q;
    q.sensors = Eigen::Map<const Eigen::MatrixXf>(s.values.data(), s.channel_count(), s.frame_count()).cast<double>();
    q.poses = ClipPoses(walk.clip, pose_layout, NearestFrames(walk.clip, s));
    sequences.push_back(std::move(q));
  }
  SynthesisTrainingOptions o;
  o.method = SynthesisMethod::kNeighbours;
  return TrainSynthesisModel(sequences, layout, DeviceModel{}.output_rate, skeleton, pose_layout, 0.95, o);
}

int Run(const Options& options) {
  ImportedClip source;
  SynthesisModel model;
  if (options.model.empty()) {
    SyntheticWalkOptions o;
    o.frames = 600;
    o.speed = 1.3;
    o.stride_frequency = 0.95;
    source = MakeSyntheticWalk(o);
    model = BuiltInModel(DefaultAccelerometerLayout(*source.clip.skeleton), source.clip.skeleton);
  } else {
    model = ReadSynthesisAssetFile(options.model);
    if (!options.clip.empty()) source = ImportClip(options.clip);
  }
  SensorStream stream;
  if (!options.sensors.empty()) {
    stream = ReadSensorCsv(options.sensors);
  } else if (source.clip.skeleton) {
    DeviceModel device;
    device.seed = 7;  // not a training seed
    stream = SimulateSensors(source.clip, model.layout, device);
  } else {
    throw Error("give --clip or --sensors with --model");
  }
  const std::vector<int> columns = stream.Columns(model.channels, options.sensors.empty() ? "the simulated sensors" : options.sensors);
  const bool have_truth = source.clip.skeleton && source.clip.skeleton->LayoutHash() == model.skeleton->LayoutHash();
  const std::vector<int> truth_frames = have_truth ? NearestFrames(source.clip, stream) : std::vector<int>{};

  // The character: the model's skeleton (the truth's own when there is one: the same joints).
  const Skeleton& skeleton = have_truth ? *source.clip.skeleton : *model.skeleton;
  const int n = skeleton.joint_count();
  std::vector<TransformT<double>> rest(static_cast<std::size_t>(n)), local(rest.size()), truth_local(rest.size());
  RestLocalPose<double>(skeleton, rest);
  std::vector<glm::dmat4> model_space(rest.size()), truth_space(rest.size());
  std::vector<float> frame(model.channels.size());
  MotionSynthesizer synth(model);

  const int frames = options.frames < 0 ? stream.frame_count() : std::min(options.frames, stream.frame_count());
  double synth_us = 0.0, pose_us = 0.0, error_cm = 0.0;
  for (int f = 0; f < frames; ++f) {
    for (std::size_t c = 0; c < columns.size(); ++c) frame[c] = stream.frame(f)[columns[c]];
    const auto t0 = std::chrono::steady_clock::now();
    const std::span<const double> pose = synth.Push(frame);
    const auto t1 = std::chrono::steady_clock::now();
    // Root: where the truth stands and faces (accelerometers observe neither), else at the model's height.
    local = rest;
    glm::dvec3 root_position(0.0, model.root_height, 0.0);
    glm::dquat heading = HeadingOf(rest[0].rotation);
    if (have_truth) {
      ClipFrameLocalPose<double>(source.clip, truth_frames[f], truth_local);
      root_position = truth_local[0].translation;
      heading = HeadingOf(truth_local[0].rotation);
    }
    model.pose_layout.ToLocal(pose.data(), root_position, heading, local);
    LocalToModel<double>(skeleton, local, model_space);
    const auto t2 = std::chrono::steady_clock::now();
    synth_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
    pose_us += std::chrono::duration<double, std::micro>(t2 - t1).count();
    if (have_truth) {
      LocalToModel<double>(skeleton, truth_local, truth_space);
      double e = 0.0;
      for (int j = 0; j < n; ++j) e += glm::length(glm::dvec3(model_space[j][3]) - glm::dvec3(truth_space[j][3]));
      error_cm += 100.0 * e / n;
      if (!options.quiet && f % 60 == 0)
        std::printf("frame %5d: synthesis %6.1f us, local-to-model %5.1f us, joint error %5.2f cm\n", f, std::chrono::duration<double, std::micro>(t1 - t0).count(),
                    std::chrono::duration<double, std::micro>(t2 - t1).count(), 100.0 * e / n);
    }
  }
  std::printf("%d frames done (%s): %.1f us synthesis + %.1f us local-to-model per frame", frames, SynthesisMethodName(model.method, model.embedding),
              synth_us / std::max(1, frames), pose_us / std::max(1, frames));
  if (have_truth) std::printf(", mean joint error %.2f cm against the source", error_cm / std::max(1, frames));
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "wavanim-puppet: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--model") options.model = value();
    else if (a == "--clip") options.clip = value();
    else if (a == "--sensors") options.sensors = value();
    else if (a == "--frames") options.frames = std::atoi(value().c_str());
    else if (a == "--quiet") options.quiet = true;
    else if (a == "--help" || a == "-h") {
      std::printf("usage: wavanim-puppet [--model M.wsynth (--clip C | --sensors S.csv)] [--frames N] [--quiet]\n");
      return 0;
    } else {
      std::fprintf(stderr, "wavanim-puppet: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  try {
    return Run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavanim-puppet: %s\n", e.what());
    return 1;
  }
}

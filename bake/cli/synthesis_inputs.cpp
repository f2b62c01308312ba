#include "synthesis_inputs.h"

#include <cstdlib>

#include "pose_inputs.h"

#include <cstdio>

#include "wavanim/base/error.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/bake/retarget.h"
#include "wavanim/runtime/local_pose.h"

namespace wavanim::cli {

const std::set<std::string> kSensorOptionNames = {"layout", "rate", "output-rate", "noise", "seed", "smoothing"};
const char* kSensorOptionsHelp =
    "sensor options (docs/synthesis.md#sensor-model):\n"
    "  --layout L.json   the sensors and where they sit (default: the paper's eight accelerometers on both\n"
    "                    forearms, upper arms, shins and thighs, found by joint name)\n"
    "  --rate HZ         device packets per second (default 100, the Wii remote's)\n"
    "  --output-rate HZ  the receive buffer's constant frame rate (default 60, the paper's)\n"
    "  --noise S         scale of every device error: bias, gain, noise, misalignment, jitter, losses\n"
    "                    (default 1, the documented ADXL330 model; 0: ideal readings)\n"
    "  --seed N          the noise seed (default 1)\n"
    "  --smoothing S     sigma (seconds) of the Gaussian smoothing of the mocap before differencing\n"
    "                    (default 0.025: mocap marker jitter would otherwise dominate the acceleration)\n";

DeviceModel DeviceModelFrom(const Arguments& args) {
  DeviceModel m;
  m.device_rate = args.number("rate", m.device_rate);
  m.output_rate = args.number("output-rate", m.output_rate);
  m.seed = static_cast<std::uint64_t>(args.number("seed", 1));
  m.smoothing_s = args.number("smoothing", m.smoothing_s);
  if (!(m.smoothing_s >= 0.0 && m.smoothing_s <= 1.0)) throw UsageError("--smoothing must be in [0, 1] seconds");
  const double s = args.number("noise", 1.0);
  if (!(s >= 0.0 && s <= 100.0)) throw UsageError("--noise must be in [0, 100]");
  if (s == 0.0) {
    DeviceModel ideal = DeviceModel::Ideal();
    ideal.output_rate = m.output_rate;
    ideal.device_rate = m.device_rate;
    ideal.smoothing_s = m.smoothing_s;
    return ideal;
  }
  m.jitter_ms *= s;
  m.drop_fraction = std::min(0.9, m.drop_fraction * s);
  m.misalignment_deg *= s;
  m.accelerometer.noise_density_ug *= s;
  m.accelerometer.bias_g *= s;
  m.accelerometer.gain_error *= s;
  m.gyroscope.noise_rad_s *= s;
  m.gyroscope.bias_rad_s *= s;
  m.tracker.position_noise_m *= s;
  m.tracker.orientation_noise_deg *= s;
  return m;
}

SensorLayout SensorLayoutFrom(const Arguments& args, const Skeleton& skeleton) {
  if (const auto path = args.value("layout")) return ReadSensorLayout(*path);
  return DefaultAccelerometerLayout(skeleton);
}

std::vector<ImportedClip> LoadClipsOnto(const std::vector<std::string>& files, const ImportOptions& options,
                                        std::shared_ptr<const Skeleton>& skeleton) {
  std::vector<ImportedClip> clips;
  for (const std::string& file : files) {
    ImportedClip c = ImportClip(file, options);
    if (!skeleton) skeleton = c.clip.skeleton;
    if (c.clip.skeleton->LayoutHash() != skeleton->LayoutHash()) {
      const RetargetMap map = FindRetargetMap(*c.clip.skeleton, *skeleton);
      c.clip = RetargetClip(c.clip, skeleton, map);
    }
    clips.push_back(std::move(c));
  }
  return clips;
}

SimulatedClip SimulateClip(const Clip& clip, const SensorLayout& layout, DeviceModel model, const SynthesisPoseLayout& pose_layout, std::uint64_t session) {
  model.seed = model.seed * 0x9E3779B97F4A7C15ull + session;
  const SensorStream stream = SimulateSensors(clip, layout, model);
  SimulatedClip out;
  out.frames = NearestFrames(clip, stream);
  out.sequence.sensors = Eigen::Map<const Eigen::MatrixXf>(stream.values.data(), stream.channel_count(), stream.frame_count()).cast<double>();
  out.sequence.poses = ClipPoses(clip, pose_layout, out.frames);
  return out;
}

Eigen::MatrixXd StreamMatrix(const SensorStream& stream, const std::vector<std::string>& channels, const std::string& what) {
  const std::vector<int> columns = stream.Columns(channels, what);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(channels.size()), stream.frame_count());
  for (int f = 0; f < stream.frame_count(); ++f)
    for (std::size_t c = 0; c < columns.size(); ++c) m(static_cast<Eigen::Index>(c), f) = stream.frame(f)[columns[c]];
  return m;
}

double MeanRootHeight(const std::vector<ImportedClip>& clips) {
  double sum = 0.0;
  long long n = 0;
  for (const ImportedClip& c : clips) {
    std::vector<TransformT<double>> local(static_cast<std::size_t>(c.clip.skeleton->joint_count()));
    for (int f = 0; f < c.clip.frame_count; ++f) {
      ClipFrameLocalPose<double>(c.clip, f, local);
      sum += local[0].translation.y;
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

const std::set<std::string> kSynthesisMethodOptionNames = {"method", "k", "database", "gravity", "window", "projection", "clusters", "experts", "neighbours", "dimensions", "history", "fusion-weight"};
const char* kSynthesisMethodHelp =
    "model options (docs/synthesis.md#models):\n"
    "  --method M        knn (default: ours, the k nearest database frames on a window of readings), lle (the\n"
    "                    paper's LLE + GMM + RBF), pca (its earlier PCA version), experts (a mixture of linear\n"
    "                    experts on the window), linear, nearest\n"
    "  --clusters K      lle/pca: GMM clusters of the pose database (default 40)\n"
    "  --experts K       experts: mixture components (default 24)\n"
    "  --k K             knn: neighbours averaged (default 16); --database N  knn/nearest: frames kept\n"
    "                    (spread evenly over the training set; default 20000); --gravity W  knn: how far each\n"
    "                    instrumented bone turns so that the neighbours' averaged reading agrees with its\n"
    "                    accelerometer's (default: chosen on held-out clips; 0: off)\n"
    "  --window T,T,...  knn/experts/linear/nearest: time constants (s) of the reading averages appended to\n"
    "                    each frame (default 0.05,0.15,0.4); --projection P  knn: PCA dimensions (default 24)\n"
    "  --neighbours k    lle: neighbours (default 12);  --dimensions d  lle/pca: embedding size (default 6)\n"
    "  --history H       lle/pca/experts: outputs the quadratic predictor fits (default 5; 0: no fusion)\n"
    "  --fusion-weight W the regression's weight against the prediction (default: chosen on held-out clips)\n";

void SetSynthesisMethod(const std::string& method, SynthesisTrainingOptions& o) {
  o.embedding = SynthesisEmbedding::kLle;
  if (method == "knn") o.method = SynthesisMethod::kNeighbours;
  else if (method == "experts") o.method = SynthesisMethod::kExperts;
  else if (method == "lle") o.method = SynthesisMethod::kClusterRbf;
  else if (method == "pca") o.method = SynthesisMethod::kClusterRbf, o.embedding = SynthesisEmbedding::kPca;
  else if (method == "linear") o.method = SynthesisMethod::kLinear;
  else if (method == "nearest") o.method = SynthesisMethod::kNearest;
  else throw UsageError("--method: unknown method '" + method + "' (knn, lle, pca, experts, linear, nearest)");
}

SynthesisTrainingOptions SynthesisTrainingOptionsFrom(const Arguments& args) {
  SynthesisTrainingOptions o;
  SetSynthesisMethod(args.value("method").value_or("knn"), o);
  o.clusters = static_cast<int>(args.number("clusters", o.clusters));
  o.experts = static_cast<int>(args.number("experts", o.experts));
  o.neighbours = static_cast<int>(args.number("k", o.neighbours));
  o.nearest_frames = static_cast<int>(args.number("database", o.nearest_frames));
  o.gravity_weight = args.number("gravity", o.gravity_weight);
  if (args.value("gravity") && !(o.gravity_weight >= 0.0 && o.gravity_weight <= 1.0)) throw UsageError("--gravity must be in [0, 1]");
  if (o.nearest_frames < 1) throw UsageError("--database must be at least 1");
  o.projection_dimensions = static_cast<int>(args.number("projection", o.projection_dimensions));
  if (o.projection_dimensions < 1) throw UsageError("--projection must be at least 1");
  if (const auto window = args.value("window")) {
    o.window_seconds.clear();
    for (const std::string& t : SplitList(*window)) {
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      if (end == t.c_str() || *end != '\0' || !(v > 0.0 && v < 100.0)) throw UsageError("--window: '" + t + "' is not a time constant in (0, 100) s");
      o.window_seconds.push_back(v);
    }
    if (o.window_seconds.size() > 8) throw UsageError("--window: at most 8 time constants");
  }
  if (o.neighbours < 1 || o.neighbours > 64) throw UsageError("--k must be in 1..64");
  o.lle.neighbours = static_cast<int>(args.number("neighbours", o.lle.neighbours));
  o.lle.dimensions = static_cast<int>(args.number("dimensions", o.lle.dimensions));
  o.history = static_cast<int>(args.number("history", o.history));
  o.detect_weight = args.number("fusion-weight", -1.0);
  o.seed = static_cast<std::uint64_t>(args.number("seed", 1));
  if (o.clusters < 1 || o.experts < 1 || o.lle.neighbours < 2 || o.lle.dimensions < 1) throw UsageError("bad --clusters, --experts, --neighbours or --dimensions");
  if (o.history < 0 || o.history > 64 || o.history == 1 || o.history == 2) throw UsageError("--history must be 0 or 3..64");
  if (args.value("fusion-weight") && !(o.detect_weight >= 0.0 && o.detect_weight <= 1.0)) throw UsageError("--fusion-weight must be in [0, 1]");
  return o;
}

}  // namespace wavanim::cli

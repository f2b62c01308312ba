// synthesis/: the sensor model (rest, free fall, rotation, device effects),
// the sensor CSV and layout files, the pose vector, the metrics, training,
// the .wsynth asset and determinism.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "test_support.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/synthetic_walk.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/synthesis/column_table.h"
#include "wavanim/synthesis/embedding.h"
#include "wavanim/synthesis/motion_synthesizer.h"
#include "wavanim/synthesis/sensor_simulation.h"
#include "wavanim/synthesis/synthesis_asset.h"
#include "wavanim/synthesis/synthesis_metrics.h"
#include "wavanim/synthesis/synthesis_training.h"

namespace wavanim {
namespace {

// One joint at the origin with translation and quaternion channels: its
// motion is exactly what the test writes.
Clip RigidBody(int frames, double rate, const std::function<void(int, glm::dvec3&, glm::dquat&)>& motion) {
  auto s = std::make_shared<Skeleton>();
  s->joints.push_back(Joint{"body", -1, {}, RotationOrder::ZYX, {}, {}});
  for (const ChannelType t : {ChannelType::kTranslationX, ChannelType::kTranslationY, ChannelType::kTranslationZ, ChannelType::kQuaternionX,
                              ChannelType::kQuaternionY, ChannelType::kQuaternionZ, ChannelType::kQuaternionW})
    s->channels.push_back({0, t});
  EXPECT_EQ(s->Finalize(), "");
  Clip clip;
  clip.skeleton = s;
  clip.sample_rate = rate;
  clip.Allocate(frames);
  for (int f = 0; f < frames; ++f) {
    glm::dvec3 p(0.0);
    glm::dquat q(1.0, 0.0, 0.0, 0.0);
    motion(f, p, q);
    const double v[7] = {p.x, p.y, p.z, q.x, q.y, q.z, q.w};
    for (int c = 0; c < 7; ++c) clip.channel(c)[f] = static_cast<float>(v[c]);
  }
  return clip;
}

SensorLayout OneSensor(SensorKind kind, glm::dquat orientation = {1.0, 0.0, 0.0, 0.0}) {
  SensorLayout layout;
  layout.sensors.push_back({"s", "body", kind, glm::dvec3(0.0), orientation});
  return layout;
}

TEST(SensorModel, AtRestReadsOneGUpInTheSensorFrame) {
  const Clip still = RigidBody(60, 60.0, [](int, glm::dvec3& p, glm::dquat&) { p = {0.3, 1.0, -0.2}; });
  const SensorStream s = SimulateSensors(still, OneSensor(SensorKind::kAccelerometer), DeviceModel::Ideal());
  ASSERT_EQ(s.channels, (std::vector<std::string>{"s.ax", "s.ay", "s.az"}));
  for (int f = 0; f < s.frame_count(); ++f) {
    EXPECT_NEAR(s.frame(f)[0], 0.0, 1e-4);
    EXPECT_NEAR(s.frame(f)[1], kStandardGravity, 1e-4);
    EXPECT_NEAR(s.frame(f)[2], 0.0, 1e-4);
  }
}

TEST(SensorModel, AKnownRotationRotatesTheReading) {
  // The sensor turned 90 degrees about X: its +Z axis points down, so gravity's
  // reaction (+g up) reads along -Z... R^T (0, g, 0) with R = Rx(90): (0, 0, -g).
  const glm::dquat turn = glm::angleAxis(glm::radians(90.0), glm::dvec3(1.0, 0.0, 0.0));
  const Clip still = RigidBody(30, 60.0, [](int, glm::dvec3& p, glm::dquat&) { p = {0.0, 1.0, 0.0}; });
  const SensorStream mounted = SimulateSensors(still, OneSensor(SensorKind::kAccelerometer, turn), DeviceModel::Ideal());
  const Clip turned = RigidBody(30, 60.0, [&](int, glm::dvec3& p, glm::dquat& q) { p = {0.0, 1.0, 0.0}, q = turn; });
  const SensorStream body = SimulateSensors(turned, OneSensor(SensorKind::kAccelerometer), DeviceModel::Ideal());
  const glm::dvec3 expected = glm::conjugate(turn) * glm::dvec3(0.0, kStandardGravity, 0.0);
  for (const SensorStream* s : {&mounted, &body})
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s->frame(10)[a], expected[a], 1e-4) << a;
  EXPECT_NEAR(expected.z, -kStandardGravity, 1e-9);
}

TEST(SensorModel, FreeFallReadsZero) {
  const double rate = 120.0;
  const Clip fall = RigidBody(240, rate, [&](int f, glm::dvec3& p, glm::dquat& q) {
    const double t = f / rate;
    p = {0.5 * t, 20.0 - 0.5 * kStandardGravity * t * t, 0.0};
    q = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1.0, 2.0, 3.0)));
  });
  const SensorStream s = SimulateSensors(fall, OneSensor(SensorKind::kAccelerometer), DeviceModel::Ideal());
  // Away from the ends, where the smoothing window is cut off.
  for (int f = 10; f + 10 < s.frame_count(); ++f)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.frame(f)[a], 0.0, 1e-3) << f;
}

TEST(SensorModel, GyroscopeReadsTheBodyRate) {
  const double rate = 120.0, w = 2.0;  // rad/s about the world's Y, body tilted about X
  const glm::dquat tilt = glm::angleAxis(0.5, glm::dvec3(1.0, 0.0, 0.0));
  const Clip spin = RigidBody(240, rate, [&](int f, glm::dvec3&, glm::dquat& q) { q = glm::angleAxis(w * f / rate, glm::dvec3(0.0, 1.0, 0.0)) * tilt; });
  const SensorStream s = SimulateSensors(spin, OneSensor(SensorKind::kGyroscope), DeviceModel::Ideal());
  const glm::dvec3 expected = glm::conjugate(tilt) * glm::dvec3(0.0, w, 0.0);  // the world rate in the body frame
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.frame(40)[a], expected[a], 1e-3);
}

TEST(SensorModel, DeviceClipsQuantisesAndIsDeterministic) {
  // 5 g upward for a moment: the accelerometer clips at +3 g.
  const double rate = 120.0;
  const Clip jump = RigidBody(240, rate, [&](int f, glm::dvec3& p, glm::dquat&) {
    const double t = f / rate;
    p = {0.0, 1.0 + 0.5 * 4.0 * kStandardGravity * t * t, 0.0};
  });
  DeviceModel m;
  m.misalignment_deg = 0.0, m.accelerometer.bias_g = 0.0, m.accelerometer.gain_error = 0.0;
  const SensorStream a = SimulateSensors(jump, OneSensor(SensorKind::kAccelerometer), m);
  const double step = 2.0 * 3.0 * kStandardGravity / 1024.0;
  for (int f = 20; f + 20 < a.frame_count(); ++f) {
    EXPECT_NEAR(a.frame(f)[1], 3.0 * kStandardGravity, 1e-4) << f;  // clipped (the mean of clipped packets)
    // The other axes are noise around 0, on the quantisation grid (a mean of one or two packets).
    const double half_steps = a.frame(f)[0] / (0.5 * step);
    EXPECT_NEAR(half_steps, std::round(half_steps), 1e-3);
  }
  EXPECT_EQ(SensorCsvText(a), SensorCsvText(SimulateSensors(jump, OneSensor(SensorKind::kAccelerometer), m)));
  m.seed = 2;
  EXPECT_NE(SensorCsvText(a), SensorCsvText(SimulateSensors(jump, OneSensor(SensorKind::kAccelerometer), m)));
}

TEST(SensorModel, ThePaperLayoutFindsTheLimbs) {
  const ImportedClip walk = MakeSyntheticWalk();
  const SensorLayout layout = DefaultAccelerometerLayout(*walk.clip.skeleton);
  ASSERT_EQ(layout.sensors.size(), 8u);
  EXPECT_EQ(layout.sensors[0].joint, "LeftForeArm");
  EXPECT_EQ(layout.sensors[1].joint, "RightForeArm");
  EXPECT_EQ(layout.sensors[7].joint, "RightUpLeg");
  EXPECT_NEAR(layout.sensors[0].offset.x, 0.125, 1e-6);  // half-way down the 25 cm forearm
  const SensorLayout again = ParseSensorLayout(SensorLayoutJson(layout), "layout.json");
  EXPECT_EQ(SensorLayoutJson(again), SensorLayoutJson(layout));
}

void ExpectImportError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one containing: " << part;
  } catch (const ImportError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(SensorFiles, CsvRoundTripAndBadInput) {
  const ImportedClip walk = MakeSyntheticWalk();
  const SensorStream s = SimulateSensors(walk.clip, DefaultAccelerometerLayout(*walk.clip.skeleton), DeviceModel{});
  const SensorStream back = ParseSensorCsv(SensorCsvText(s), "s.csv");
  EXPECT_EQ(back.channels, s.channels);
  EXPECT_EQ(back.values, s.values);  // exact: the shortest round-trip decimals
  EXPECT_NEAR(back.rate(), 60.0, 1e-7);
  ExpectImportError([] { ParseSensorCsv("t,a.ax\n0,1\n", "s.csv"); }, "s.csv:1: the header's first column must be 'time'");
  ExpectImportError([] { ParseSensorCsv("time,a.ax,a.ax\n", "s.csv"); }, "appears twice");
  ExpectImportError([] { ParseSensorCsv("time,a.ax,a.ay\n0,1\n", "s.csv"); }, "s.csv:2: expected 3 values, found 2");
  ExpectImportError([] { ParseSensorCsv("time,a.ax\n0,1\n0.1,nan\n", "s.csv"); }, "s.csv:3: column 2 ('nan') is not a finite number");
  ExpectImportError([] { ParseSensorCsv("time,a.ax\n0,1\n0.1,2\n0.1,3\n", "s.csv"); }, "s.csv:4: time 0.1 does not increase");
  ExpectImportError([] { ParseSensorCsv("# only a comment\n", "s.csv"); }, "no header line");
  ExpectImportError([] { ParseSensorCsv("time,a.ax\n0,1e39\n", "s.csv"); }, "out of float range");
  EXPECT_THROW(back.Columns({"l_forearm.ax", "nose.ax"}, "s.csv"), Error);
}

TEST(SensorFiles, RecordedTrialTablesByColumnNameAndBadInput) {
  const ColumnTable t = ParseColumnTable("// Vicon export\r\nframe,qRPV_w,LFEP_x\r\n1,0.5,-2e-3\n\n2,1,3\n", "v.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.Column("LFEP_x", "v.csv"), 2);
  EXPECT_DOUBLE_EQ(t.rows[0][2], -2e-3);
  EXPECT_DOUBLE_EQ(t.rows[1][1], 1.0);
  ExpectImportError([&] { t.Column("RFEP_x", "v.csv"); }, "v.csv: no column RFEP_x");
  ExpectImportError([] { ParseColumnTable("a,b\n1,2\n3\n", "v.csv"); }, "v.csv:3: expected 2 values, found 1");
  ExpectImportError([] { ParseColumnTable("a,b\n1,inf\n", "v.csv"); }, "v.csv:2: 'inf' is not a finite number");
  ExpectImportError([] { ParseColumnTable("a,b\n1,2x\n", "v.csv"); }, "'2x' is not a finite number");
  ExpectImportError([] { ParseColumnTable("// only metadata\na,b\n", "v.csv"); }, "v.csv: no data rows");
}

TEST(SensorFiles, LayoutErrorsNameThePlace) {
  ExpectImportError([] { ParseSensorLayout("{\"sensors\": [{\"name\": \"a\", \"joint\": \"j\", \"kind\": \"magnet\"}]}", "l.json"); },
                    "l.json:sensors[0].kind: unknown sensor kind 'magnet'");
  ExpectImportError([] { ParseSensorLayout("{\"sensors\": [{\"name\": \"a\", \"joint\": \"j\"}, {\"name\": \"a\", \"joint\": \"k\"}]}", "l.json"); },
                    "used twice");
  ExpectImportError([] { ParseSensorLayout("{\"sensors\": [{\"name\": \"a\", \"joint\": \"j\", \"offset\": [1, 2]}]}", "l.json"); },
                    "sensors[0].offset: expected 3 numbers");
  ExpectImportError([] { ParseSensorLayout("[1,", "l.json"); }, "not valid JSON");
}

TEST(SynthesisPose, ClipPosesRoundTripAndTheOracleHasNoError) {
  const ImportedClip walk = MakeSyntheticWalk();
  const Clip& clip = walk.clip;
  const SynthesisPoseLayout layout = SynthesisPoseLayout::FromSkeleton(*clip.skeleton);
  std::vector<int> frames;
  for (int f = 0; f < clip.frame_count; f += 2) frames.push_back(f);
  const Eigen::MatrixXd poses = ClipPoses(clip, layout, frames);
  // Every quaternion is a unit one with w >= 0.
  for (Eigen::Index k = 0; k < poses.rows(); k += 4) {
    EXPECT_NEAR(poses.middleRows(k, 4).colwise().norm().maxCoeff(), 1.0, 1e-9);
    EXPECT_GE(poses.row(k).minCoeff(), 0.0);
  }
  const Clip played = PosesToClip(clip.skeleton, layout, poses, 60.0, glm::dvec3(0.0, 1.0, 0.0));
  std::vector<int> all(static_cast<std::size_t>(played.frame_count));
  std::iota(all.begin(), all.end(), 0);
  EXPECT_LT((ClipPoses(played, layout, all) - poses).cwiseAbs().maxCoeff(), 1e-5);
  const SynthesisErrors oracle = MeasureSynthesis(clip, frames, layout, poses, 60.0);
  EXPECT_LT(oracle.normalised_rms, 1e-9);
  EXPECT_LT(oracle.position_cm, 1e-6);
  EXPECT_LT(oracle.position_aligned_cm, 1e-6);
  EXPECT_NEAR(oracle.jerk, oracle.truth_jerk, 1e-9);
  // A constant pose (the first) is wrong by a measurable amount.
  const Eigen::MatrixXd still = poses.col(0).replicate(1, poses.cols());
  const SynthesisErrors constant = MeasureSynthesis(clip, frames, layout, still, 60.0);
  EXPECT_GT(constant.position_aligned_cm, 1.0);
  EXPECT_GT(constant.angle_deg, 1.0);
}

TEST(Embedding, LleUnrollsACurve) {
  // Points along a helix in 3-D: the 1-D embedding orders them by the curve parameter.
  const int n = 300;
  Eigen::MatrixXd X(3, n);
  for (int i = 0; i < n; ++i) {
    const double t = 3.0 * i / n;
    X.col(i) << std::cos(2.0 * t), std::sin(2.0 * t), 0.8 * t;
  }
  LleOptions o;
  o.neighbours = 8;
  o.dimensions = 1;
  const Eigen::MatrixXd y = LocallyLinearEmbedding(X, o);
  ASSERT_EQ(y.rows(), 1);
  // Monotone (in one direction or the other) over the middle of the curve.
  int increasing = 0, decreasing = 0;
  for (int i = 20; i + 21 < n; ++i) (y(0, i + 1) > y(0, i) ? increasing : decreasing)++;
  EXPECT_GE(std::max(increasing, decreasing), (n - 41) * 95 / 100);
  EXPECT_EQ(PcaEmbedding(X, 2).rows(), 2);
}

// Synthetic walks with a few speeds and turn rates, sensors from the paper's layout.
struct WalkData {
  std::vector<ImportedClip> clips;
  std::vector<SynthesisSequence> sequences;
  std::vector<std::vector<int>> frames;
  SensorLayout layout;
  SynthesisPoseLayout pose_layout;
};
WalkData MakeWalks(int count, std::uint64_t seed) {
  WalkData d;
  for (int i = 0; i < count; ++i) {
    SyntheticWalkOptions o;
    o.frames = 240;
    o.speed = 0.9 + 0.15 * i;
    o.stride_frequency = 0.75 + 0.1 * i;
    o.turn_degrees_per_second = 10.0 * (i % 3);
    d.clips.push_back(MakeSyntheticWalk(o));
  }
  d.layout = DefaultAccelerometerLayout(*d.clips[0].clip.skeleton);
  d.pose_layout = SynthesisPoseLayout::FromSkeleton(*d.clips[0].clip.skeleton);
  DeviceModel device;
  device.seed = seed;
  for (const ImportedClip& c : d.clips) {
    const SensorStream s = SimulateSensors(c.clip, d.layout, device);
    d.frames.push_back(NearestFrames(c.clip, s));
    SynthesisSequence q;
    q.sensors = Eigen::Map<const Eigen::MatrixXf>(s.values.data(), s.channel_count(), s.frame_count()).cast<double>();
    q.poses = ClipPoses(c.clip, d.pose_layout, d.frames.back());
    d.sequences.push_back(std::move(q));
  }
  return d;
}

TEST(SynthesisModels, EveryMethodBeatsTheMeanPoseAndItsAssetSynthesizesTheSame) {
  const WalkData train = MakeWalks(6, 1);
  const WalkData test = MakeWalks(6, 99);  // the same motions, other sensor noise
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(train.pose_layout.size());
  Eigen::Index frames = 0;
  for (const SynthesisSequence& s : train.sequences) mean += s.poses.rowwise().sum(), frames += s.poses.cols();
  mean /= static_cast<double>(frames);
  NormalizePose(mean);
  const int held = 4;  // a clip of the test set
  const Eigen::MatrixXd mean_poses = mean.replicate(1, test.sequences[held].poses.cols());
  const double mean_error = MeasureSynthesis(test.clips[held].clip, test.frames[held], test.pose_layout, mean_poses, 60.0).position_cm;
  struct Case {
    SynthesisMethod method;
    SynthesisEmbedding embedding;
  };
  for (const Case c : {Case{SynthesisMethod::kClusterRbf, SynthesisEmbedding::kLle}, Case{SynthesisMethod::kClusterRbf, SynthesisEmbedding::kPca},
                       Case{SynthesisMethod::kNearest, SynthesisEmbedding::kNone}, Case{SynthesisMethod::kLinear, SynthesisEmbedding::kNone},
                       Case{SynthesisMethod::kExperts, SynthesisEmbedding::kNone}, Case{SynthesisMethod::kNeighbours, SynthesisEmbedding::kNone}}) {
    SynthesisTrainingOptions o;
    o.method = c.method;
    o.embedding = c.embedding;
    o.database_frames = 500;
    o.clusters = 5;
    o.experts = 4;
    o.lle.dimensions = 4;
    o.nearest_frames = 500;
    const std::string name = SynthesisMethodName(c.method, c.embedding);
    const SynthesisModel model = TrainSynthesisModel(train.sequences, train.layout, 60.0, train.clips[0].clip.skeleton, train.pose_layout, 0.9, o);
    const Eigen::MatrixXd out = RunSynthesis(model, test.sequences[held].sensors);
    const SynthesisErrors e = MeasureSynthesis(test.clips[held].clip, test.frames[held], test.pose_layout, out, model.rate);
    EXPECT_LT(e.position_cm, 0.5 * mean_error) << name << ": mean pose " << mean_error << " cm";
    // The asset holds the model exactly: the same bytes again and the same poses.
    const std::string bytes = WriteSynthesisAsset(model);
    const SynthesisModel loaded = ReadSynthesisAsset(bytes, "m.wsynth");
    EXPECT_EQ(WriteSynthesisAsset(loaded), bytes) << name;
    EXPECT_EQ(RunSynthesis(loaded, test.sequences[held].sensors), out) << name;
    // Training is deterministic.
    if (c.method == SynthesisMethod::kClusterRbf || c.method == SynthesisMethod::kNeighbours)
      EXPECT_EQ(WriteSynthesisAsset(TrainSynthesisModel(train.sequences, train.layout, 60.0, train.clips[0].clip.skeleton, train.pose_layout, 0.9, o)),
              bytes)
        << name;
  }
}

// A clip holding one frame of `walk` for `frames` frames.
Clip StillClip(const Clip& walk, int frame, int frames) {
  Clip c;
  c.skeleton = walk.skeleton;
  c.sample_rate = walk.sample_rate;
  c.Allocate(frames);
  for (int ch = 0; ch < c.channel_count(); ++ch)
    for (int f = 0; f < frames; ++f) c.channel(ch)[f] = walk.value(ch, frame);
  return c;
}

TEST(SynthesisModels, GravityAlignmentTurnsEachBoneToItsReading) {
  // The database holds one still pose; the test stands still in another. With
  // the full alignment weight every instrumented bone ends up with "up" where
  // its accelerometer reads it.
  const ImportedClip walk = MakeSyntheticWalk();
  const Clip database = StillClip(walk.clip, 10, 120), test = StillClip(walk.clip, 70, 120);
  const SensorLayout layout = DefaultAccelerometerLayout(*walk.clip.skeleton);
  const SynthesisPoseLayout pose_layout = SynthesisPoseLayout::FromSkeleton(*walk.clip.skeleton);
  const SensorStream train_stream = SimulateSensors(database, layout, DeviceModel::Ideal());
  SynthesisSequence sequence;
  sequence.sensors = Eigen::Map<const Eigen::MatrixXf>(train_stream.values.data(), train_stream.channel_count(), train_stream.frame_count()).cast<double>();
  sequence.poses = ClipPoses(database, pose_layout, NearestFrames(database, train_stream));
  SynthesisTrainingOptions o;
  o.method = SynthesisMethod::kNeighbours;
  o.neighbours = 1, o.history = 0, o.smoothing_seconds = 0.0, o.gravity_weight = 1.0;
  const SynthesisModel model = TrainSynthesisModel({sequence}, layout, 60.0, walk.clip.skeleton, pose_layout, 0.9, o);
  const SensorStream readings = SimulateSensors(test, layout, DeviceModel::Ideal());
  const Eigen::MatrixXd sensors =
      Eigen::Map<const Eigen::MatrixXf>(readings.values.data(), readings.channel_count(), readings.frame_count()).cast<double>();
  const Eigen::MatrixXd out = RunSynthesis(model, sensors);
  // The output pose's bones, root tilt as estimated (heading does not move "up").
  const Skeleton& s = *walk.clip.skeleton;
  std::vector<TransformT<double>> local(static_cast<std::size_t>(s.joint_count())), world(local.size());
  RestLocalPose<double>(s, local);
  pose_layout.ToLocal(out.col(out.cols() - 1).data(), glm::dvec3(0.0), glm::dquat(1.0, 0.0, 0.0, 0.0), local);
  LocalToModelTransforms<double>(s, local, world);
  const std::vector<int> joints = layout.ResolveJoints(s);
  double worst = 0.0, before = 0.0;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const glm::dvec3 read = glm::normalize(glm::dvec3(readings.frame(readings.frame_count() - 1)[3 * i], readings.frame(readings.frame_count() - 1)[3 * i + 1],
                                                      readings.frame(readings.frame_count() - 1)[3 * i + 2]));
    const glm::dvec3 predicted = glm::conjugate(world[joints[i]].rotation * layout.sensors[i].orientation) * glm::dvec3(0.0, 1.0, 0.0);
    worst = std::max(worst, glm::length(predicted - read));
    const glm::dvec3 database_read = glm::normalize(glm::dvec3(train_stream.frame(0)[3 * i], train_stream.frame(0)[3 * i + 1], train_stream.frame(0)[3 * i + 2]));
    before = std::max(before, glm::length(database_read - read));
  }
  EXPECT_GT(before, 0.05);  // the two poses differ where the sensors are
  EXPECT_LT(worst, 1e-4);
}

TEST(SynthesisAsset, BadBytesGetAClearError) {
  const WalkData train = MakeWalks(2, 1);
  SynthesisTrainingOptions o;
  o.method = SynthesisMethod::kLinear;
  const SynthesisModel model = TrainSynthesisModel(train.sequences, train.layout, 60.0, train.clips[0].clip.skeleton, train.pose_layout, 0.9, o);
  const std::string bytes = WriteSynthesisAsset(model);
  ExpectImportError([&] { ReadSynthesisAsset(bytes.substr(0, 20), "m.wsynth"); }, "m.wsynth:byte 0: too small");
  ExpectImportError([&] { ReadSynthesisAsset(bytes.substr(0, bytes.size() - 1), "m.wsynth"); }, "truncated");
  std::string flipped = bytes;
  flipped[200] = static_cast<char>(flipped[200] ^ 0x10);
  ExpectImportError([&] { ReadSynthesisAsset(flipped, "m.wsynth"); }, "checksum mismatch");
  std::string magic = bytes;
  magic[0] = 'X';
  ExpectImportError([&] { ReadSynthesisAsset(magic, "m.wsynth"); }, "bad magic");
  // Every truncation is refused, none crashes.
  for (std::size_t n = 0; n < bytes.size(); n += 97) EXPECT_THROW(ReadSynthesisAsset(bytes.substr(0, n), "m.wsynth"), ImportError);
}

}  // namespace
}  // namespace wavanim

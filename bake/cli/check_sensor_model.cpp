// wavanim check-sensor-model: the accelerometer model against real body-worn
// IMUs recorded together with optical mocap (the gaittoolbox / "Neura Sparse"
// layout of ../shared/data/imu/gaittoolbox-s02, docs/synthesis.md#sensor-check).
//
// Each IMU rides a Vicon segment: the segment's orientation and the midpoint
// of its two joint centres drive a virtual accelerometer through
// SimulateSensors (ideal device, the mocap smoothing under test). How the IMU
// is turned on its segment is not known (the mount orientation, an open
// parameter): it is fitted by Kabsch on the first half of the trial and the
// readings are compared on the second half.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <filesystem>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "json_text.h"
#include "wavanim/base/atomic_file.h"
#include "wavanim/base/error.h"
#include "wavanim/synthesis/column_table.h"
#include "wavanim/synthesis/sensor_simulation.h"

namespace wavanim::cli {

namespace {

struct Mount {
  const char* imu;       // file suffix
  const char* segment;   // Vicon orientation column prefix (q...)
  const char* from;      // joint centres whose midpoint the IMU sits at
  const char* to;
};
// The Vicon segments of the nine IMUs (the README's column names).
constexpr Mount kMounts[] = {
    {"Pelvis", "qRPV", "LFEP", "RFEP"},     {"L_UpLeg", "qLTH", "LFEP", "LFEO"},  {"R_UpLeg", "qRTH", "RFEP", "RFEO"},
    {"L_LowLeg", "qLSK", "LFEO", "LTIO"},   {"R_LowLeg", "qRSK", "RFEO", "RTIO"}, {"L_LowLeg2", "qLSK", "LFEO", "LTIO"},
    {"R_LowLeg2", "qRSK", "RFEO", "RTIO"},  {"L_Foot", "qLFT", "LTIO", "LTOE"},   {"R_Foot", "qRFT", "RTIO", "RTOE"},
};

}  // namespace

int CheckSensorModel(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"smoothing", "trial", "report"}, {"json"});
  if (args.help()) {
    std::printf(
        "usage: wavanim check-sensor-model DIR [--trial S02-Trial-Walk-1] [--smoothing S] [--json] [--report R.json]\n\n"
        "Simulates the accelerometer of each IMU in DIR from the Vicon segments of the same trial and compares it\n"
        "with the measured readings (docs/synthesis.md#sensor-check): RMS error (m/s^2) and correlation per axis.\n"
        "The IMU's orientation on its segment is fitted on the first half, the comparison made on the second.\n"
        "--smoothing: the mocap smoothing sigma in seconds (default: the sensor model's, 0.025).\n");
    return 0;
  }
  if (args.positional().size() != 1) throw UsageError("expected DIR");
  const std::filesystem::path dir = args.positional()[0];
  const std::string trial = args.value("trial").value_or("S02-Trial-Walk-1");
  const std::string vicon_path = (dir / (trial + ".csv")).string();
  const ColumnTable vicon = ReadColumnTable(vicon_path);
  const int n = static_cast<int>(vicon.rows.size());
  const double rate = 100.0;  // the data set's rate (its '// fs=100' line)

  // One root joint per IMU, driven by its segment, in a Y-up world (the
  // simulator's): (x, y, z) Z-up -> (x, z, -y).
  const glm::dquat z_to_y = glm::angleAxis(-0.5 * std::numbers::pi, glm::dvec3(1.0, 0.0, 0.0));
  auto skeleton = std::make_shared<Skeleton>();
  for (const Mount& m : kMounts) {
    const int j = skeleton->joint_count();
    skeleton->joints.push_back(Joint{m.imu, -1, {}, RotationOrder::ZYX, {}, {}});
    for (const ChannelType t : {ChannelType::kTranslationX, ChannelType::kTranslationY, ChannelType::kTranslationZ, ChannelType::kQuaternionX,
                                ChannelType::kQuaternionY, ChannelType::kQuaternionZ, ChannelType::kQuaternionW})
      skeleton->channels.push_back({j, t});
  }
  if (std::string e = skeleton->Finalize(); !e.empty()) throw Error(e);
  Clip clip;
  clip.skeleton = skeleton;
  clip.sample_rate = rate;
  clip.Allocate(n);
  for (std::size_t s = 0; s < std::size(kMounts); ++s) {
    const Mount& m = kMounts[s];
    const int q0 = vicon.Column(std::string(m.segment) + "_1", vicon_path), a = vicon.Column(std::string(m.from) + "_1", vicon_path),
              b = vicon.Column(std::string(m.to) + "_1", vicon_path);
    glm::dquat previous(1.0, 0.0, 0.0, 0.0);
    for (int f = 0; f < n; ++f) {
      const std::vector<double>& r = vicon.rows[f];
      const glm::dvec3 p = z_to_y * (0.5 * (glm::dvec3(r[a], r[a + 1], r[a + 2]) + glm::dvec3(r[b], r[b + 1], r[b + 2])));
      glm::dquat q = z_to_y * glm::normalize(glm::dquat(r[q0], r[q0 + 1], r[q0 + 2], r[q0 + 3]));  // w first
      if (glm::dot(q, previous) < 0.0) q = -q;
      previous = q;
      const double v[7] = {p.x, p.y, p.z, q.x, q.y, q.z, q.w};
      for (int c = 0; c < 7; ++c) clip.channel(static_cast<int>(7 * s) + c)[f] = static_cast<float>(v[c]);
    }
  }
  DeviceModel device = DeviceModel::Ideal();
  device.output_rate = rate;
  device.smoothing_s = args.number("smoothing", DeviceModel{}.smoothing_s);
  SensorLayout layout;
  for (const Mount& m : kMounts) layout.sensors.push_back({m.imu, m.imu, SensorKind::kAccelerometer, glm::dvec3(0.0), glm::dquat(1.0, 0.0, 0.0, 0.0)});
  const SensorStream segment_frame = SimulateSensors(clip, layout, device);
  const int half = n / 2;

  nlohmann::ordered_json out;
  out["trial"] = trial;
  out["smoothing_s"] = device.smoothing_s;
  out["frames"] = n;
  out["sensors"] = nlohmann::ordered_json::array();
  std::fprintf(stderr, "%-10s %28s %28s %8s\n", "IMU", "RMS x y z (m/s^2)", "correlation x y z", "mount deg");
  double pooled_rms = 0.0, pooled_corr = 0.0;
  for (std::size_t s = 0; s < std::size(kMounts); ++s) {
    const std::string imu_path = (dir / (trial + "-" + kMounts[s].imu + ".csv")).string();
    const ColumnTable imu = ReadColumnTable(imu_path);
    if (static_cast<int>(imu.rows.size()) != n) throw ImportError(imu_path, "", std::to_string(imu.rows.size()) + " rows, the Vicon file has " + std::to_string(n));
    const int acc = imu.Column("acc_1", imu_path);
    Eigen::MatrixXd measured(3, n), simulated(3, n);
    for (int f = 0; f < n; ++f)
      for (int a = 0; a < 3; ++a) measured(a, f) = imu.rows[f][acc + a], simulated(a, f) = segment_frame.frame(f)[3 * s + a];
    // Mount rotation M with measured ~ M^T simulated, fitted on the first half (Kabsch).
    const Eigen::Matrix3d H = measured.leftCols(half) * simulated.leftCols(half).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    const Eigen::Matrix3d M = svd.matrixV() * D * svd.matrixU().transpose();  // maps measured to simulated
    const Eigen::MatrixXd predicted = M.transpose() * simulated.rightCols(n - half);
    const Eigen::MatrixXd truth = measured.rightCols(n - half);
    nlohmann::ordered_json row;
    row["imu"] = kMounts[s].imu;
    std::array<double, 3> rms{}, corr{};
    for (int a = 0; a < 3; ++a) {
      const Eigen::ArrayXd p = predicted.row(a).transpose().array(), t = truth.row(a).transpose().array();
      rms[a] = std::sqrt((p - t).square().mean());
      const Eigen::ArrayXd pc = p - p.mean(), tc = t - t.mean();
      corr[a] = (pc * tc).sum() / std::sqrt(pc.square().sum() * tc.square().sum());
      pooled_rms += rms[a] / 27.0, pooled_corr += corr[a] / 27.0;
    }
    const double angle = std::acos(std::clamp(0.5 * (M.trace() - 1.0), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    row["rms"] = rms;
    row["correlation"] = corr;
    row["mount_rotation_deg"] = angle;
    out["sensors"].push_back(row);
    std::fprintf(stderr, "%-10s %8.2f %8.2f %8.2f    %8.3f %8.3f %8.3f    %7.1f\n", kMounts[s].imu, rms[0], rms[1], rms[2], corr[0], corr[1], corr[2], angle);
  }
  out["mean_rms"] = pooled_rms;
  out["mean_correlation"] = pooled_corr;
  std::fprintf(stderr, "mean over the 27 axes: RMS %.2f m/s^2, correlation %.3f (smoothing %.3f s)\n", pooled_rms, pooled_corr, device.smoothing_s);
  if (args.flag("json")) std::printf("%s\n", JsonText(out).c_str());
  if (const auto path = args.value("report")) WriteFileAtomically(*path, JsonText(out) + "\n");
  return 0;
}

}  // namespace wavanim::cli

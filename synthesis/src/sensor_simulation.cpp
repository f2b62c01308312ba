#include "wavanim/synthesis/sensor_simulation.h"

#include <algorithm>
#include <cmath>

#include "wavanim/bake/random_normal.h"
#include "wavanim/base/error.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"

namespace wavanim {

namespace {

enum Purpose : std::uint64_t { kMounting = 1, kSession = 2, kPackets = 3 };

// The ideal motion of one mount at the clip's frames.
struct MountTrack {
  std::vector<glm::dvec3> position, acceleration, angular_rate;  // world; world; sensor frame
  std::vector<glm::dquat> orientation;                            // sensor to world
};

struct MountState {
  glm::dvec3 position, specific_force, angular_rate;
  glm::dquat orientation;
};

const glm::dvec3 kGravity(0.0, -kStandardGravity, 0.0);

std::vector<glm::dvec3> GaussianSmooth(const std::vector<glm::dvec3>& x, double sigma_frames) {
  if (!(sigma_frames > 0.05) || x.size() < 3) return x;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma_frames));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double total = 0.0;
  for (int i = -radius; i <= radius; ++i) total += kernel[i + radius] = std::exp(-0.5 * i * i / (sigma_frames * sigma_frames));
  const int n = static_cast<int>(x.size());
  std::vector<glm::dvec3> out(x.size());
  for (int f = 0; f < n; ++f) {
    glm::dvec3 sum(0.0);
    for (int i = -radius; i <= radius; ++i) sum += kernel[i + radius] * x[std::clamp(f + i, 0, n - 1)];
    out[f] = sum / total;
  }
  return out;
}

glm::dvec3 RotationVector(const glm::dquat& q_in) {
  const glm::dquat q = q_in.w < 0.0 ? -q_in : q_in;
  const double s = glm::length(glm::dvec3(q.x, q.y, q.z));
  if (s < 1e-12) return 2.0 * glm::dvec3(q.x, q.y, q.z);
  return (2.0 * std::atan2(s, q.w) / s) * glm::dvec3(q.x, q.y, q.z);
}

glm::dquat FromRotationVector(const glm::dvec3& v) {
  const double angle = glm::length(v);
  if (angle < 1e-12) return glm::normalize(glm::dquat(1.0, 0.5 * v.x, 0.5 * v.y, 0.5 * v.z));
  return glm::angleAxis(angle, v / angle);
}

std::vector<MountTrack> TrackMounts(const Clip& clip, const SensorLayout& layout, const std::vector<int>& joints, double smoothing_s) {
  const Skeleton& skeleton = *clip.skeleton;
  const int n = clip.frame_count;
  std::vector<MountTrack> tracks(layout.sensors.size());
  for (MountTrack& t : tracks) t.position.resize(n), t.orientation.resize(n);
  std::vector<TransformT<double>> local(static_cast<std::size_t>(skeleton.joint_count())), model(local.size());
  for (int f = 0; f < n; ++f) {
    ClipFrameLocalPose<double>(clip, f, local);
    LocalToModelTransforms<double>(skeleton, local, model);
    for (std::size_t s = 0; s < tracks.size(); ++s) {
      const TransformT<double>& joint = model[joints[s]];
      tracks[s].position[f] = joint.translation + joint.rotation * (joint.scale * layout.sensors[s].offset);
      glm::dquat q = glm::normalize(joint.rotation * layout.sensors[s].orientation);
      if (f > 0 && glm::dot(q, tracks[s].orientation[f - 1]) < 0.0) q = -q;  // continuous sign
      tracks[s].orientation[f] = q;
    }
  }
  const double rate = clip.sample_rate;
  for (MountTrack& t : tracks) {
    const std::vector<glm::dvec3> smooth = GaussianSmooth(t.position, smoothing_s * rate);
    t.acceleration.assign(n, glm::dvec3(0.0));
    t.angular_rate.assign(n, glm::dvec3(0.0));
    for (int f = 1; f + 1 < n; ++f) {
      t.acceleration[f] = (smooth[f + 1] - 2.0 * smooth[f] + smooth[f - 1]) * (rate * rate);
      t.angular_rate[f] = RotationVector(glm::conjugate(t.orientation[f - 1]) * t.orientation[f + 1]) * (0.5 * rate);
    }
    if (n >= 3) {
      t.acceleration[0] = t.acceleration[1], t.acceleration[n - 1] = t.acceleration[n - 2];
      t.angular_rate[0] = t.angular_rate[1], t.angular_rate[n - 1] = t.angular_rate[n - 2];
    }
  }
  return tracks;
}

// The ideal state of a mount at time t (seconds), interpolated between frames.
MountState StateAt(const MountTrack& t, double time, double rate) {
  const int n = static_cast<int>(t.position.size());
  const double u = std::clamp(time * rate, 0.0, static_cast<double>(n - 1));
  const int f0 = std::min(static_cast<int>(u), n - 1), f1 = std::min(f0 + 1, n - 1);
  const double a = u - f0;
  MountState s;
  s.position = glm::mix(t.position[f0], t.position[f1], a);
  s.orientation = glm::normalize(glm::slerp(t.orientation[f0], t.orientation[f1], a));
  const glm::dvec3 acceleration = glm::mix(t.acceleration[f0], t.acceleration[f1], a);
  s.specific_force = glm::conjugate(s.orientation) * (acceleration - kGravity);
  s.angular_rate = glm::mix(t.angular_rate[f0], t.angular_rate[f1], a);
  return s;
}

void CheckModel(const DeviceModel& m) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(m.device_rate) || m.device_rate > 10000.0) throw Error("sensor model: the device rate must be in (0, 10000] Hz");
  if (!positive(m.output_rate) || m.output_rate > 10000.0) throw Error("sensor model: the output rate must be in (0, 10000] Hz");
  if (!(m.drop_fraction >= 0.0 && m.drop_fraction < 1.0)) throw Error("sensor model: the drop fraction must be in [0, 1)");
  if (!non_negative(m.jitter_ms) || !non_negative(m.misalignment_deg) || !non_negative(m.smoothing_s))
    throw Error("sensor model: jitter, misalignment and smoothing must be non-negative");
  const AccelerometerModel& a = m.accelerometer;
  if (!positive(a.range_g) || a.bits < 0 || a.bits > 24 || !non_negative(a.noise_density_ug) || !non_negative(a.bandwidth_hz) ||
      !non_negative(a.bias_g) || !non_negative(a.gain_error))
    throw Error("sensor model: bad accelerometer parameters (range > 0, 0 <= bits <= 24, the rest >= 0)");
  const GyroscopeModel& g = m.gyroscope;
  if (!positive(g.range_rad_s) || g.bits < 0 || g.bits > 24 || !non_negative(g.noise_rad_s) || !non_negative(g.bias_rad_s))
    throw Error("sensor model: bad gyroscope parameters");
  if (!non_negative(m.tracker.position_noise_m) || !non_negative(m.tracker.orientation_noise_deg)) throw Error("sensor model: bad tracker parameters");
}

// Clip to +-range and round to the device's steps (bits = 0: no quantisation).
double Digitise(double v, double range, int bits) {
  v = std::clamp(v, -range, range);
  if (bits <= 0) return v;
  const double step = 2.0 * range / std::ldexp(1.0, bits);
  return std::clamp(std::round(v / step) * step, -range, range);
}

// One sensor's fixed errors for the session and its packet noise.
class Device {
 public:
  Device(const DeviceModel& m, SensorKind kind, std::uint64_t index) : m_(m), kind_(kind), noise_(RandomNormal::Stream(m.seed, kPackets, index)) {
    RandomNormal mounting = RandomNormal::Stream(m.seed, kMounting, index);
    const double sigma = m.misalignment_deg * std::numbers::pi / 180.0;
    misalignment_ = FromRotationVector(sigma * glm::dvec3(mounting.Normal(), mounting.Normal(), mounting.Normal()));
    RandomNormal session = RandomNormal::Stream(m.seed, kSession, index);
    for (int a = 0; a < 3; ++a) {
      if (kind == SensorKind::kAccelerometer) {
        gain_[a] = 1.0 + m.accelerometer.gain_error * session.Normal();
        bias_[a] = m.accelerometer.bias_g * kStandardGravity * session.Normal();
      } else if (kind == SensorKind::kGyroscope) {
        bias_[a] = m.gyroscope.bias_rad_s * session.Normal();
      }
    }
    // ADXL330: rms noise = density * sqrt(1.6 * bandwidth) for its single-pole filter.
    accelerometer_noise_ = m.accelerometer.noise_density_ug * 1e-6 * kStandardGravity * std::sqrt(1.6 * m.accelerometer.bandwidth_hz);
  }

  // The device's reading of an ideal state; `out` has SensorChannelCount values.
  void Read(const MountState& s, double* out) {
    const glm::dquat measured = s.orientation * misalignment_;
    if (kind_ == SensorKind::kTracker) {
      const double n = m_.tracker.position_noise_m;
      const glm::dvec3 p = s.position + n * glm::dvec3(noise_.Normal(), noise_.Normal(), noise_.Normal());
      const double sigma = m_.tracker.orientation_noise_deg * std::numbers::pi / 180.0;
      glm::dquat q = glm::normalize(measured * FromRotationVector(sigma * glm::dvec3(noise_.Normal(), noise_.Normal(), noise_.Normal())));
      if (q.w < 0.0) q = -q;
      const double v[7] = {p.x, p.y, p.z, q.w, q.x, q.y, q.z};
      std::copy(v, v + 7, out);
      return;
    }
    // The misaligned sensor frame sees the vector rotated by its error.
    const glm::dvec3 ideal = kind_ == SensorKind::kAccelerometer ? s.specific_force : s.angular_rate;
    const glm::dvec3 v = glm::conjugate(misalignment_) * ideal;
    for (int a = 0; a < 3; ++a) {
      if (kind_ == SensorKind::kAccelerometer) {
        const double x = gain_[a] * v[a] + bias_[a] + accelerometer_noise_ * noise_.Normal();
        out[a] = Digitise(x, m_.accelerometer.range_g * kStandardGravity, m_.accelerometer.bits);
      } else {
        const double x = v[a] + bias_[a] + m_.gyroscope.noise_rad_s * noise_.Normal();
        out[a] = Digitise(x, m_.gyroscope.range_rad_s, m_.gyroscope.bits);
      }
    }
  }
  RandomNormal& packets() { return noise_; }

 private:
  const DeviceModel& m_;
  SensorKind kind_;
  RandomNormal noise_;
  glm::dquat misalignment_{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 gain_{1.0}, bias_{0.0};
  double accelerometer_noise_ = 0.0;
};

void IdealReading(SensorKind kind, const MountState& s, double* out) {
  if (kind == SensorKind::kAccelerometer) {
    for (int a = 0; a < 3; ++a) out[a] = s.specific_force[a];
  } else if (kind == SensorKind::kGyroscope) {
    for (int a = 0; a < 3; ++a) out[a] = s.angular_rate[a];
  } else {
    const glm::dquat q = s.orientation.w < 0.0 ? -s.orientation : s.orientation;
    const double v[7] = {s.position.x, s.position.y, s.position.z, q.w, q.x, q.y, q.z};
    std::copy(v, v + 7, out);
  }
}

}  // namespace

DeviceModel DeviceModel::Ideal() {
  DeviceModel m;
  m.ideal = true;
  return m;
}

SensorStream SimulateSensors(const Clip& clip, const SensorLayout& layout, const DeviceModel& model) {
  CheckModel(model);
  if (!clip.skeleton || clip.frame_count < 1) throw Error("simulate sensors: the clip has no frames");
  if (std::string e = layout.Validate(); !e.empty()) throw Error("sensor layout: " + e);
  const std::vector<int> joints = layout.ResolveJoints(*clip.skeleton);
  const std::vector<MountTrack> tracks = TrackMounts(clip, layout, joints, model.smoothing_s);
  const double rate = clip.sample_rate, duration = clip.duration();

  SensorStream out;
  out.channels = layout.ChannelNames();
  const int snapshots = static_cast<int>(std::floor(duration * model.output_rate + 1e-9)) + 1;
  out.times.resize(static_cast<std::size_t>(snapshots));
  for (int n = 0; n < snapshots; ++n) out.times[n] = n / model.output_rate;
  const std::size_t width = out.channels.size();
  out.values.assign(width * static_cast<std::size_t>(snapshots), 0.0f);

  std::size_t column = 0;
  double reading[7], sum[7], last[7];
  for (std::size_t s = 0; s < layout.sensors.size(); ++s) {
    const SensorKind kind = layout.sensors[s].kind;
    const int channels = SensorChannelCount(kind);
    if (model.ideal) {
      for (int n = 0; n < snapshots; ++n) {
        IdealReading(kind, StateAt(tracks[s], out.times[n], rate), reading);
        for (int c = 0; c < channels; ++c) out.values[n * width + column + c] = static_cast<float>(reading[c]);
      }
      column += static_cast<std::size_t>(channels);
      continue;
    }
    Device device(model, kind, s);
    // Packets sampled at k / device_rate, arriving after a non-negative delay.
    long long k = 0;
    double next_sample = 0.0, next_arrival = 0.0;
    bool have_packet = false, have_last = false;
    auto draw_packet = [&]() {
      for (;;) {
        next_sample = static_cast<double>(k++) / model.device_rate;
        if (next_sample > duration + 1.0 / model.device_rate) return false;
        next_arrival = next_sample + std::abs(device.packets().Normal()) * model.jitter_ms * 1e-3;
        if (device.packets().Uniform() >= model.drop_fraction) return true;
      }
    };
    have_packet = draw_packet();
    // Packets may overtake each other by at most a few jitter sigmas; the
    // buffer collects by arrival, so keep the next few in flight sorted.
    std::vector<std::pair<double, std::array<double, 7>>> in_flight;
    for (int n = 0; n < snapshots; ++n) {
      const double snapshot = out.times[n];
      while (have_packet && next_sample <= snapshot + 10.0 * model.jitter_ms * 1e-3 + 1e-12) {
        std::array<double, 7> r{};
        device.Read(StateAt(tracks[s], std::min(next_sample, duration), rate), r.data());
        in_flight.emplace_back(next_arrival, r);
        have_packet = draw_packet();
      }
      std::fill(sum, sum + 7, 0.0);
      int received = 0;
      for (std::size_t i = 0; i < in_flight.size();) {
        if (in_flight[i].first <= snapshot + 1e-12) {
          for (int c = 0; c < channels; ++c) sum[c] += in_flight[i].second[c];
          ++received;
          in_flight[i] = in_flight.back();
          in_flight.pop_back();
        } else {
          ++i;
        }
      }
      if (received > 0) {
        for (int c = 0; c < channels; ++c) last[c] = sum[c] / received;
        if (kind == SensorKind::kTracker) {  // a mean of unit quaternions, renormalised
          const double norm = std::sqrt(last[3] * last[3] + last[4] * last[4] + last[5] * last[5] + last[6] * last[6]);
          for (int c = 3; c < 7; ++c) last[c] /= norm;
        }
        have_last = true;
      } else if (!have_last) {
        // Nothing received yet: the device's first reading stands in.
        device.Read(StateAt(tracks[s], 0.0, rate), last);
        have_last = true;
      }
      for (int c = 0; c < channels; ++c) out.values[n * width + column + c] = static_cast<float>(last[c]);
    }
    column += static_cast<std::size_t>(channels);
  }
  return out;
}

std::vector<int> NearestFrames(const Clip& clip, const SensorStream& stream) {
  std::vector<int> frames(stream.times.size());
  for (std::size_t i = 0; i < frames.size(); ++i)
    frames[i] = std::clamp(static_cast<int>(std::lround(stream.times[i] * clip.sample_rate)), 0, std::max(clip.frame_count - 1, 0));
  return frames;
}

}  // namespace wavanim

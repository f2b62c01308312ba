#include "wavanim/synthesis/synthesis_training.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "wavanim/base/error.h"
#include "wavanim/pose_prior/mfa_em.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/local_to_model.h"
#include "wavanim/synthesis/motion_synthesizer.h"
#include "wavanim/synthesis/synthesis_asset.h"

namespace wavanim {

namespace {

// The features the synthesizer computes, for a whole sequence (F x T).
Eigen::MatrixXd SequenceFeatures(const SynthesisModel& model, const Eigen::MatrixXd& sensors) {
  const Eigen::Index m = sensors.rows(), T = sensors.cols();
  const std::size_t windows = model.window_seconds.size();
  Eigen::MatrixXd f(m * static_cast<Eigen::Index>(1 + windows), T);
  for (Eigen::Index t = 0; t < T; ++t)
    f.col(t).head(m) = ((sensors.col(t).cast<float>().cast<double>() - model.sensor_mean).array() / model.sensor_scale.array()).matrix();
  for (std::size_t w = 0; w < windows; ++w) {
    const double alpha = 1.0 - std::exp(-1.0 / (model.rate * model.window_seconds[w]));
    auto ema = f.middleRows(m * static_cast<Eigen::Index>(w + 1), m);
    for (Eigen::Index t = 0; t < T; ++t) ema.col(t) = t == 0 ? Eigen::VectorXd(f.col(0).head(m)) : Eigen::VectorXd(ema.col(t - 1) + alpha * (f.col(t).head(m) - ema.col(t - 1)));
  }
  return f;
}

// Each accelerometer's reading averaged as the synthesizer averages it for
// the reading alignment (3 per accelerometer x T).
Eigen::MatrixXd AccelerometerAverages(const SynthesisModel& model, const Eigen::MatrixXd& sensors) {
  std::vector<Eigen::Index> rows;
  Eigen::Index channel = 0;
  for (const SensorMount& m : model.layout.sensors) {
    if (m.kind == SensorKind::kAccelerometer)
      for (int a = 0; a < 3; ++a) rows.push_back(channel + a);
    channel += SensorChannelCount(m.kind);
  }
  const double alpha = 1.0 - std::exp(-1.0 / (model.rate * model.gravity_seconds));
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), sensors.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    double average = 0.0;
    for (Eigen::Index t = 0; t < sensors.cols(); ++t) {
      const double v = static_cast<float>(sensors(rows[r], t));
      average = t == 0 ? v : average + alpha * (v - average);
      out(static_cast<Eigen::Index>(r), t) = average;
    }
  }
  return out;
}

std::vector<Eigen::Index> EvenlySpaced(Eigen::Index n, Eigen::Index count) {
  count = std::min(n, count);
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(count));
  for (Eigen::Index i = 0; i < count; ++i) idx[i] = i * n / count;
  return idx;
}

Eigen::MatrixXd Columns(const Eigen::MatrixXd& X, const std::vector<Eigen::Index>& idx) {
  Eigen::MatrixXd out(X.rows(), static_cast<Eigen::Index>(idx.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = X.col(idx[i]);
  return out;
}

// A Gaussian mixture (diagonal covariances) by the pose prior's EM with no
// factors; one thread, so that the model does not depend on the machine.
MfaModel FitGmm(const Eigen::MatrixXd& X, int components, std::uint64_t seed) {
  EmOptions o;
  o.components = std::max(1, std::min<int>(components, static_cast<int>(X.cols() / 4)));
  o.factors = 0;
  o.max_iterations = 60;
  o.seed = seed;
  o.threads = 1;
  o.psi_floor_absolute = 1e-6;
  return TrainMfa(X, o).model;
}

// Responsibilities (K x N) of a mixture for the columns of X.
Eigen::MatrixXd Responsibilities(const MfaModel& gmm, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd log_density, projection;
  gmm.ComponentLogDensities(X, log_density, projection);
  for (Eigen::Index i = 0; i < log_density.cols(); ++i) {
    auto col = log_density.col(i);
    col = (col.array() - col.maxCoeff()).exp().matrix();
    col /= col.sum();
  }
  return log_density;
}

// map (D x (F + 1)) minimising sum_i r_i |q_i - map [x_i; 1]|^2 + ridge |map|^2
// (the bias column unpenalised).
Eigen::MatrixXd WeightedRidge(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Q, const Eigen::VectorXd* r, double ridge) {
  const Eigen::Index F = X.rows(), N = X.cols();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(F + 1, F + 1), B = Eigen::MatrixXd::Zero(Q.rows(), F + 1);
  constexpr Eigen::Index kBlock = 4096;
  Eigen::MatrixXd Xt(F + 1, kBlock);
  for (Eigen::Index begin = 0; begin < N; begin += kBlock) {
    const Eigen::Index w = std::min(kBlock, N - begin);
    Xt.resize(F + 1, w);
    Xt.topRows(F) = X.middleCols(begin, w);
    Xt.row(F).setOnes();
    Eigen::MatrixXd Xr = Xt;
    if (r) Xr = Xr.array().rowwise() * r->segment(begin, w).transpose().array();
    A.noalias() += Xr * Xt.transpose();
    B.noalias() += Q.middleCols(begin, w) * Xr.transpose();
  }
  A.diagonal().head(F).array() += ridge;
  A(F, F) += 1e-9 * (A(F, F) + 1.0);
  return A.ldlt().solve(B.transpose()).transpose();
}

// The first `dimensions` principal axes of the columns of X, as rows (P x F).
Eigen::MatrixXd PrincipalAxes(const Eigen::MatrixXd& X, int dimensions) {
  const Eigen::VectorXd mean = X.rowwise().mean();
  const Eigen::MatrixXd centred = X.colwise() - mean;
  const Eigen::MatrixXd covariance = centred * centred.transpose() / static_cast<double>(std::max<Eigen::Index>(1, X.cols() - 1));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  Eigen::MatrixXd axes = eig.eigenvectors().rightCols(dimensions).rowwise().reverse().transpose();
  for (Eigen::Index r = 0; r < axes.rows(); ++r) {  // a fixed sign: the largest entry positive
    Eigen::Index at = 0;
    axes.row(r).cwiseAbs().maxCoeff(&at);
    if (axes(r, at) < 0.0) axes.row(r) = -axes.row(r);
  }
  return axes;
}

void TrainClusterRbf(SynthesisModel& model, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Q, const SynthesisTrainingOptions& o) {
  const std::vector<Eigen::Index> db = EvenlySpaced(X.cols(), o.database_frames);
  const Eigen::MatrixXd features = Columns(X, db), poses = Columns(Q, db);
  const Eigen::Index N = features.cols();
  if (N < 3 * o.clusters) throw Error("synthesis: " + std::to_string(N) + " database frames are too few for " + std::to_string(o.clusters) + " clusters");
  const Eigen::MatrixXd embedded = o.embedding == SynthesisEmbedding::kPca ? PcaEmbedding(poses, o.lle.dimensions) : LocallyLinearEmbedding(poses, o.lle);
  const MfaModel gmm = FitGmm(embedded, o.clusters, o.seed);
  const Eigen::MatrixXd resp = Responsibilities(gmm, embedded);
  std::vector<std::vector<Eigen::Index>> members(static_cast<std::size_t>(resp.rows()));
  for (Eigen::Index i = 0; i < N; ++i) {
    Eigen::Index best = 0;
    resp.col(i).maxCoeff(&best);
    members[best].push_back(i);
  }
  model.clusters.clear();
  double squared = 0.0;
  Eigen::Index counted = 0;
  for (const std::vector<Eigen::Index>& all : members) {
    if (all.size() < 2) continue;
    RbfCluster c;
    const Eigen::MatrixXd member_features = Columns(features, all), member_poses = Columns(poses, all);
    c.sensor_mean = member_features.rowwise().mean();
    c.pose_mean = member_poses.rowwise().mean();
    squared += (member_features.colwise() - c.sensor_mean).colwise().squaredNorm().sum();
    counted += member_features.cols();
    std::vector<Eigen::Index> picked = EvenlySpaced(static_cast<Eigen::Index>(all.size()), o.rbf_centres);
    for (Eigen::Index& p : picked) p = all[p];
    c.centres = Columns(features, picked);
    const Eigen::MatrixXd targets = Columns(poses, picked).colwise() - c.pose_mean;
    const Eigen::Index P = c.centres.cols();
    Eigen::MatrixXd d2(P, P);
    for (Eigen::Index a = 0; a < P; ++a)
      for (Eigen::Index b = 0; b < P; ++b) d2(a, b) = (c.centres.col(a) - c.centres.col(b)).squaredNorm();
    // Width from the local density: the distance to the n-th nearest other
    // centre (the paper's "dynamic" width), at least a small fraction of the
    // cluster's spread so that duplicates do not make a zero width.
    c.widths.resize(P);
    const double spread = std::sqrt(std::max(1e-12, d2.mean()));
    std::vector<double> row(static_cast<std::size_t>(P));
    for (Eigen::Index a = 0; a < P; ++a) {
      for (Eigen::Index b = 0; b < P; ++b) row[b] = d2(a, b);
      const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(o.width_neighbours), row.size() - 1);
      std::nth_element(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(n), row.end());
      c.widths[a] = std::max(std::sqrt(row[n]), 0.05 * spread);
    }
    Eigen::MatrixXd phi(P, P);
    for (Eigen::Index a = 0; a < P; ++a)
      for (Eigen::Index b = 0; b < P; ++b) phi(a, b) = std::exp(-0.5 * d2(a, b) / (c.widths[b] * c.widths[b]));
    phi.diagonal().array() += o.rbf_ridge;
    c.weights = phi.partialPivLu().solve(targets.transpose()).transpose();
    model.clusters.push_back(std::move(c));
  }
  model.detection_variance = std::max(1e-9, squared / std::max<Eigen::Index>(1, counted) / static_cast<double>(features.rows()));
  model.top_clusters = std::min<int>(3, static_cast<int>(model.clusters.size()));
}

void TrainExperts(SynthesisModel& model, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Q, const SynthesisTrainingOptions& o) {
  if (X.cols() < 4 * o.experts) throw Error("synthesis: " + std::to_string(X.cols()) + " frames are too few for " + std::to_string(o.experts) + " experts");
  const MfaModel gmm = FitGmm(X, o.experts, o.seed);
  const Eigen::MatrixXd resp = Responsibilities(gmm, X);
  model.experts.clear();
  const double log_2pi = std::log(2.0 * std::numbers::pi);
  for (int k = 0; k < gmm.component_count(); ++k) {
    const MfaComponent& c = gmm.components()[k];
    LinearExpert e;
    e.log_weight = std::log(c.weight);
    e.mean = c.mean;
    e.inverse_variance = c.psi.cwiseInverse();
    e.log_normaliser = -0.5 * (static_cast<double>(c.psi.size()) * log_2pi + c.psi.array().log().sum());
    const Eigen::VectorXd r = resp.row(k).transpose();
    e.map = WeightedRidge(X, Q, &r, o.ridge);
    model.experts.push_back(std::move(e));
  }
  model.top_clusters = std::min<int>(3, static_cast<int>(model.experts.size()));
}

SynthesisModel TrainOnce(const std::vector<SynthesisSequence>& sequences, const std::vector<int>& use, const SensorLayout& layout, double rate,
                         std::shared_ptr<const Skeleton> skeleton, const SynthesisPoseLayout& pose_layout, double root_height,
                         const SynthesisTrainingOptions& o) {
  SynthesisModel model;
  model.method = o.method;
  model.embedding = o.method == SynthesisMethod::kClusterRbf ? o.embedding : SynthesisEmbedding::kNone;
  model.layout = layout;
  model.channels = layout.ChannelNames();
  model.rate = rate;
  model.skeleton = std::move(skeleton);
  model.pose_layout = pose_layout;
  model.root_height = root_height;
  if (o.method != SynthesisMethod::kClusterRbf) model.window_seconds = o.window_seconds;
  const bool fused = o.method == SynthesisMethod::kClusterRbf || o.method == SynthesisMethod::kExperts || o.method == SynthesisMethod::kNeighbours;
  model.history = fused ? o.history : 0;
  model.detect_weight = o.detect_weight >= 0.0 ? o.detect_weight : 1.0;
  model.smoothing_seconds = o.method == SynthesisMethod::kNeighbours && o.smoothing_seconds > 0.0 ? o.smoothing_seconds : 0.0;
  model.gravity_weight = o.method == SynthesisMethod::kNeighbours && o.gravity_weight > 0.0 ? o.gravity_weight : 0.0;


  const Eigen::Index m = static_cast<Eigen::Index>(model.channels.size());
  Eigen::Index total = 0;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(m), sum2 = Eigen::VectorXd::Zero(m);
  for (const int s : use) {
    const Eigen::MatrixXd sensors = sequences[s].sensors.cast<float>().cast<double>();  // what the synthesizer sees
    sum += sensors.rowwise().sum();
    sum2 += sensors.array().square().matrix().rowwise().sum();
    total += sensors.cols();
  }
  if (total < 8) throw Error("synthesis: too few training frames (" + std::to_string(total) + ")");
  model.sensor_mean = sum / static_cast<double>(total);
  model.sensor_scale = ((sum2 / static_cast<double>(total)).array() - model.sensor_mean.array().square()).max(0.0).sqrt().matrix();
  for (Eigen::Index c = 0; c < m; ++c)
    if (!(model.sensor_scale[c] > 1e-6)) model.sensor_scale[c] = 1.0;  // a constant channel stays centred

  Eigen::MatrixXd X(model.feature_size(), total), Q(pose_layout.size(), total);
  Eigen::Index at = 0;
  for (const int s : use) {
    const Eigen::Index T = sequences[s].sensors.cols();
    X.middleCols(at, T) = SequenceFeatures(model, sequences[s].sensors);
    Q.middleCols(at, T) = sequences[s].poses;
    at += T;
  }
  switch (o.method) {
    case SynthesisMethod::kClusterRbf: TrainClusterRbf(model, X, Q, o); break;
    case SynthesisMethod::kExperts: TrainExperts(model, X, Q, o); break;
    case SynthesisMethod::kLinear: model.linear_map = WeightedRidge(X, Q, nullptr, o.ridge); break;
    case SynthesisMethod::kNearest:
    case SynthesisMethod::kNeighbours: {
      const std::vector<Eigen::Index> db = EvenlySpaced(total, o.nearest_frames);
      Eigen::MatrixXd features = Columns(X, db);
      if (o.method == SynthesisMethod::kNeighbours) {
        model.neighbours = std::min<int>(o.neighbours, static_cast<int>(db.size()));
        model.projection = PrincipalAxes(X, std::min<int>(o.projection_dimensions, static_cast<int>(X.rows())));
        features = model.projection * features;
      }
      model.database_features = features.cast<float>();
      model.database_poses = Columns(Q, db).cast<float>();
      if (o.method == SynthesisMethod::kNeighbours && o.gravity_weight != 0.0) {
        Eigen::MatrixXd G(3 * static_cast<Eigen::Index>(std::count_if(layout.sensors.begin(), layout.sensors.end(),
                                                                       [](const SensorMount& s) { return s.kind == SensorKind::kAccelerometer; })),
                          total);
        Eigen::Index column = 0;
        for (const int s : use) {
          const Eigen::MatrixXd readings = AccelerometerAverages(model, sequences[s].sensors);
          G.middleCols(column, readings.cols()) = readings;
          column += readings.cols();
        }
        model.database_readings = Columns(G, db).cast<float>();
      }
      break;
    }
  }
  RoundModelToFloat(model);  // what its asset holds
  if (std::string e = model.Validate(); !e.empty()) throw Error("synthesis: the trained model is invalid: " + e);
  return model;
}

// Joint positions of pose vectors (3 x joints per column), the root at the
// origin facing the rest heading: what the evaluation's position error
// compares, without the root's travel and heading that the poses lack.
class PosePositions {
 public:
  PosePositions(const Skeleton& skeleton, const SynthesisPoseLayout& layout) : skeleton_(skeleton), layout_(layout) {
    rest_.resize(static_cast<std::size_t>(skeleton.joint_count()));
    RestLocalPose<double>(skeleton, rest_);
  }
  Eigen::MatrixXd operator()(const Eigen::MatrixXd& poses) const {
    std::vector<TransformT<double>> local(rest_.size()), model(rest_.size());
    Eigen::MatrixXd out(3 * skeleton_.joint_count(), poses.cols());
    for (Eigen::Index t = 0; t < poses.cols(); ++t) {
      local = rest_;
      layout_.ToLocal(poses.col(t).data(), glm::dvec3(0.0), glm::dquat(1.0, 0.0, 0.0, 0.0), local);
      LocalToModelTransforms<double>(skeleton_, local, model);
      for (int j = 0; j < skeleton_.joint_count(); ++j)
        for (int a = 0; a < 3; ++a) out(3 * j + a, t) = model[j].translation[a];
    }
    return out;
  }

 private:
  const Skeleton& skeleton_;
  const SynthesisPoseLayout& layout_;
  std::vector<TransformT<double>> rest_;
};

// Sum over frames of the mean joint distance.
double PositionError(const Eigen::MatrixXd& estimate, const Eigen::MatrixXd& truth) {
  double e = 0.0;
  for (Eigen::Index t = 0; t < truth.cols(); ++t)
    for (Eigen::Index j = 0; j < truth.rows(); j += 3) e += (estimate.col(t).segment<3>(j) - truth.col(t).segment<3>(j)).norm();
  return e;
}

}  // namespace

Eigen::MatrixXd RunSynthesis(const SynthesisModel& model, const Eigen::MatrixXd& sensors) {
  MotionSynthesizer synth(model);
  Eigen::MatrixXd out(model.pose_size(), sensors.cols());
  Eigen::VectorXf frame(sensors.rows());
  for (Eigen::Index t = 0; t < sensors.cols(); ++t) {
    frame = sensors.col(t).cast<float>();
    const std::span<const double> pose = synth.Push({frame.data(), static_cast<std::size_t>(frame.size())});
    out.col(t) = Eigen::Map<const Eigen::VectorXd>(pose.data(), static_cast<Eigen::Index>(pose.size()));
  }
  return out;
}

SynthesisModel TrainSynthesisModel(const std::vector<SynthesisSequence>& sequences, const SensorLayout& layout, double rate,
                                   std::shared_ptr<const Skeleton> skeleton, const SynthesisPoseLayout& pose_layout, double root_height,
                                   const SynthesisTrainingOptions& options) {
  if (sequences.empty()) throw Error("synthesis: no training sequences");
  if (!(rate > 0.0 && std::isfinite(rate))) throw Error("synthesis: the sensor rate must be positive");
  const int m = layout.channel_count();
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const SynthesisSequence& q = sequences[s];
    if (q.sensors.rows() != m || q.poses.rows() != pose_layout.size() || q.sensors.cols() != q.poses.cols() || q.sensors.cols() == 0)
      throw Error("synthesis: training sequence " + std::to_string(s) + " has the wrong shape");
    if (!q.sensors.allFinite() || !q.poses.allFinite()) throw Error("synthesis: training sequence " + std::to_string(s) + " holds a non-finite value");
  }
  std::vector<int> all(sequences.size());
  for (std::size_t s = 0; s < sequences.size(); ++s) all[s] = static_cast<int>(s);
  SynthesisTrainingOptions o = options;
  const bool fused = (o.method == SynthesisMethod::kClusterRbf || o.method == SynthesisMethod::kExperts || o.method == SynthesisMethod::kNeighbours) &&
                     o.history >= 3;
  const bool choose_weight = fused && o.detect_weight < 0.0;
  const bool choose_smoothing = o.method == SynthesisMethod::kNeighbours && o.smoothing_seconds < 0.0;
  const bool choose_gravity = o.method == SynthesisMethod::kNeighbours && o.gravity_weight < 0.0;
  if (choose_weight || choose_smoothing || choose_gravity) {
    std::vector<int> fit, check;
    for (const int s : all) (s % 4 == 3 ? check : fit).push_back(s);
    if (check.empty() || fit.empty()) {
      // Too few sequences to choose: middle values.
      if (choose_weight) o.detect_weight = 0.8;
      if (choose_smoothing) o.smoothing_seconds = 0.025;
      if (choose_gravity) o.gravity_weight = 0.5;
    } else {
      SynthesisTrainingOptions first = o;
      first.detect_weight = 1.0;
      first.smoothing_seconds = 0.0;
      first.gravity_weight = choose_gravity ? -1.0 : o.gravity_weight;  // the readings stored either way
      SynthesisModel trial = TrainOnce(sequences, fit, layout, rate, skeleton, pose_layout, root_height, first);
      trial.gravity_weight = 0.0;
      // Chosen by the joint position error (the evaluation's measure): a
      // parent's rotation moves its whole limb, which per-joint rotation
      // errors do not see.
      const PosePositions positions(*skeleton, pose_layout);
      std::vector<Eigen::MatrixXd> truth;
      for (const int s : check) truth.push_back(positions(sequences[s].poses));
      auto held_out_error = [&]() {
        double error = 0.0;
        for (std::size_t i = 0; i < check.size(); ++i) error += PositionError(positions(RunSynthesis(trial, sequences[check[i]].sensors)), truth[i]);
        return error;
      };
      double best = std::numeric_limits<double>::infinity();
      if (choose_weight) {
        for (const double w : {1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3}) {
          trial.detect_weight = w;
          if (const double e = held_out_error(); e < best) best = e, o.detect_weight = w;
        }
      }
      trial.detect_weight = o.detect_weight >= 0.0 ? o.detect_weight : 1.0;
      if (choose_smoothing) {
        best = std::numeric_limits<double>::infinity();
        for (const double tau : {0.0, 0.025, 0.05, 0.1}) {
          trial.smoothing_seconds = tau;
          if (const double e = held_out_error(); e < best) best = e, o.smoothing_seconds = tau;
        }
      }
      trial.smoothing_seconds = std::max(0.0, o.smoothing_seconds);
      if (choose_gravity) {
        best = std::numeric_limits<double>::infinity();
        for (const double g : {0.0, 0.25, 0.5, 0.75, 1.0}) {
          trial.gravity_weight = g;
          if (const double e = held_out_error(); e < best) best = e, o.gravity_weight = g;
        }
      }
    }
  }
  return TrainOnce(sequences, all, layout, rate, std::move(skeleton), pose_layout, root_height, o);
}

}  // namespace wavanim

#include "wavanim/synthesis/synthesis_asset.h"

#include <cmath>
#include <cstring>
#include <span>

#include "wavanim/base/binary_io.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

namespace {

constexpr char kMagic[8] = {'W', 'A', 'V', 'S', 'Y', 'N', 'T', 'H'};
constexpr std::uint32_t kHeaderBytes = 32;
constexpr double kMaxValue = 1e6;        // any stored parameter's magnitude
constexpr std::uint32_t kMaxSensors = 256;
constexpr std::uint32_t kMaxParts = 100000;  // clusters, experts
constexpr std::uint32_t kMaxDatabase = 10'000'000;

template <typename M>
void Round(M& m) {
  m = m.template cast<float>().template cast<double>();
}

template <typename M>
void WriteArray(ByteWriter& w, const M& m) {  // column-major
  for (Eigen::Index i = 0; i < m.size(); ++i) w.F32(static_cast<float>(m.data()[i]));
}

class AssetReader {
 public:
  AssetReader(std::string_view bytes, const std::string& file) : in(bytes, file) {}
  double Bounded(const char* what, double lo = -kMaxValue, double hi = kMaxValue) {
    const std::size_t at = in.position();
    const double v = in.Finite(what);
    if (!(v >= lo && v <= hi)) in.Fail(at, std::string(what) + " " + std::to_string(v) + " is out of range");
    return v;
  }
  std::uint32_t Count(const char* what, std::uint32_t lo, std::uint32_t hi) {
    const std::size_t at = in.position();
    const std::uint32_t n = in.U32(what);
    if (n < lo || n > hi) in.Fail(at, std::string(what) + " " + std::to_string(n) + " is not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return n;
  }
  Eigen::MatrixXd Matrix(Eigen::Index rows, Eigen::Index cols, const char* what, double lo = -kMaxValue, double hi = kMaxValue) {
    const std::size_t at = in.position();
    const std::vector<float> v = in.FiniteFloats(static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols), what);
    Eigen::MatrixXd m(rows, cols);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(v[i] >= lo && v[i] <= hi)) in.Fail(at + 4 * i, std::string(what) + " holds a value out of range");
      m.data()[i] = v[i];
    }
    return m;
  }
  Eigen::VectorXd Vector(Eigen::Index n, const char* what, double lo = -kMaxValue, double hi = kMaxValue) {
    return Matrix(n, 1, what, lo, hi).col(0);
  }
  ByteReader in;
};

}  // namespace

void RoundModelToFloat(SynthesisModel& model) {
  Round(model.sensor_mean);
  Round(model.sensor_scale);
  for (RbfCluster& c : model.clusters) Round(c.sensor_mean), Round(c.centres), Round(c.widths), Round(c.weights), Round(c.pose_mean);
  for (LinearExpert& e : model.experts) Round(e.mean), Round(e.inverse_variance), Round(e.map);
  Round(model.linear_map);
  Round(model.projection);
}

std::string WriteSynthesisAsset(const SynthesisModel& model) {
  if (std::string e = model.Validate(); !e.empty()) throw Error("synthesis asset: " + e);
  ByteWriter w;
  for (const char c : kMagic) w.U8(static_cast<std::uint8_t>(c));
  w.U32(kSynthesisFormatVersion);
  w.U32(kHeaderBytes);
  w.U64(0);  // total bytes, patched below
  w.U8(static_cast<std::uint8_t>(model.method));
  w.U8(static_cast<std::uint8_t>(model.embedding));
  for (int i = 0; i < 6; ++i) w.U8(0);
  w.F64(model.rate);
  w.F64(model.root_height);
  w.U32(static_cast<std::uint32_t>(model.history));
  w.U32(static_cast<std::uint32_t>(model.top_clusters));
  w.F64(model.detect_weight);
  w.F64(model.detection_variance);
  w.F64(model.smoothing_seconds);
  w.F64(model.gravity_weight);
  w.F64(model.gravity_seconds);
  w.U32(static_cast<std::uint32_t>(model.layout.sensors.size()));
  for (const SensorMount& m : model.layout.sensors) {
    w.String(m.name);
    w.String(m.joint);
    w.U8(static_cast<std::uint8_t>(m.kind));
    for (int a = 0; a < 3; ++a) w.F64(m.offset[a]);
    const double q[4] = {m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z};
    for (const double v : q) w.F64(v);
  }
  WriteArray(w, model.sensor_mean);
  WriteArray(w, model.sensor_scale);
  w.U32(static_cast<std::uint32_t>(model.window_seconds.size()));
  for (const double t : model.window_seconds) w.F64(t);
  w.String(WriteSkeletonSection(*model.skeleton, 1.0));
  switch (model.method) {
    case SynthesisMethod::kClusterRbf:
      w.U32(static_cast<std::uint32_t>(model.clusters.size()));
      for (const RbfCluster& c : model.clusters) {
        w.U32(static_cast<std::uint32_t>(c.centres.cols()));
        WriteArray(w, c.sensor_mean);
        WriteArray(w, c.centres);
        WriteArray(w, c.widths);
        WriteArray(w, c.weights);
        WriteArray(w, c.pose_mean);
      }
      break;
    case SynthesisMethod::kExperts:
      w.U32(static_cast<std::uint32_t>(model.experts.size()));
      for (const LinearExpert& e : model.experts) {
        w.F64(e.log_weight);
        w.F64(e.log_normaliser);
        WriteArray(w, e.mean);
        WriteArray(w, e.inverse_variance);
        WriteArray(w, e.map);
      }
      break;
    case SynthesisMethod::kLinear: WriteArray(w, model.linear_map); break;
    case SynthesisMethod::kNearest:
    case SynthesisMethod::kNeighbours:
      w.U32(static_cast<std::uint32_t>(model.neighbours));
      w.U32(static_cast<std::uint32_t>(model.projection.rows()));
      WriteArray(w, model.projection);
      w.U32(static_cast<std::uint32_t>(model.database_features.cols()));
      WriteArray(w, model.database_features);
      WriteArray(w, model.database_poses);
      w.U32(static_cast<std::uint32_t>(model.database_readings.rows()));
      WriteArray(w, model.database_readings);
      break;
  }
  w.PatchU64(16, w.size() + 8);
  const std::uint32_t crc = Crc32(w.bytes().data(), w.size());
  w.U32(crc);
  w.U32(0);
  return std::move(w.bytes());
}

SynthesisModel ReadSynthesisAsset(std::string_view bytes, const std::string& file) {
  AssetReader r(bytes, file);
  ByteReader& in = r.in;
  if (bytes.size() < kHeaderBytes + 8) in.Fail(0, "too small for a .wsynth file (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMagic, 8) != 0) in.Fail(0, "not a .wsynth file (bad magic)");
  in.Skip(8, "magic");
  const std::uint32_t version = in.U32("version");
  if (version != kSynthesisFormatVersion)
    in.Fail(8, "format version " + std::to_string(version) + " is not supported (expected " + std::to_string(kSynthesisFormatVersion) + ")");
  if (in.U32("header size") != kHeaderBytes) in.Fail(12, "header size must be 32");
  const std::uint64_t total = in.U64("total size");
  if (total != bytes.size()) in.Fail(16, "total size " + std::to_string(total) + " but the file has " + std::to_string(bytes.size()) + " bytes (truncated?)");
  const std::uint32_t crc = Crc32(bytes.data(), bytes.size() - 8);
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 4);
  if (crc != stored) in.Fail(bytes.size() - 8, "checksum mismatch (the file is corrupt)");

  SynthesisModel model;
  const std::uint8_t method = in.U8("method"), embedding = in.U8("embedding");
  if (method > static_cast<std::uint8_t>(SynthesisMethod::kNeighbours)) in.Fail(24, "unknown method " + std::to_string(method));
  if (embedding > static_cast<std::uint8_t>(SynthesisEmbedding::kPca)) in.Fail(25, "unknown embedding " + std::to_string(embedding));
  model.method = static_cast<SynthesisMethod>(method);
  model.embedding = static_cast<SynthesisEmbedding>(embedding);
  in.Skip(6, "reserved");
  model.rate = r.Bounded("sensor rate", 1e-3, 1e4);
  model.root_height = r.Bounded("root height");
  model.history = static_cast<int>(r.Count("fusion history", 0, 64));
  model.top_clusters = static_cast<int>(r.Count("top clusters", 1, kMaxParts));
  model.detect_weight = r.Bounded("fusion weight", 0.0, 1.0);
  model.detection_variance = r.Bounded("detection variance", 1e-12, kMaxValue);
  model.smoothing_seconds = r.Bounded("output smoothing", 0.0, 10.0);
  model.gravity_weight = r.Bounded("gravity alignment weight", 0.0, 1.0);
  model.gravity_seconds = r.Bounded("gravity averaging time", 1e-3, 10.0);
  const std::uint32_t sensors = r.Count("sensor count", 1, kMaxSensors);
  for (std::uint32_t s = 0; s < sensors; ++s) {
    SensorMount m;
    m.name = in.String("sensor name", 64);
    m.joint = in.String("sensor joint", 1024);
    const std::size_t at = in.position();
    const std::uint8_t kind = in.U8("sensor kind");
    if (kind >= kSensorKindCount) in.Fail(at, "unknown sensor kind " + std::to_string(kind));
    m.kind = static_cast<SensorKind>(kind);
    for (int a = 0; a < 3; ++a) m.offset[a] = r.Bounded("sensor offset");
    m.orientation.w = r.Bounded("sensor orientation", -1.0, 1.0);
    m.orientation.x = r.Bounded("sensor orientation", -1.0, 1.0);
    m.orientation.y = r.Bounded("sensor orientation", -1.0, 1.0);
    m.orientation.z = r.Bounded("sensor orientation", -1.0, 1.0);
    model.layout.sensors.push_back(std::move(m));
  }
  if (std::string e = model.layout.Validate(); !e.empty()) in.Fail(in.position(), "sensor layout: " + e);
  model.channels = model.layout.ChannelNames();
  const Eigen::Index m = static_cast<Eigen::Index>(model.channels.size());
  model.sensor_mean = r.Vector(m, "sensor means");
  model.sensor_scale = r.Vector(m, "sensor scales", 1e-12, kMaxValue);
  const std::uint32_t windows = r.Count("window count", 0, 8);
  for (std::uint32_t t = 0; t < windows; ++t) model.window_seconds.push_back(r.Bounded("window time constant", 1e-6, 1e4));
  {
    const std::size_t at = in.position();
    const std::string section = in.String("skeleton section", 64u << 20);
    auto skeleton = std::make_shared<Skeleton>();
    if (std::string e = ReadSkeletonSection(std::as_bytes(std::span(section.data(), section.size())), skeleton.get()); !e.empty()) in.Fail(at, e);
    try {
      model.pose_layout = SynthesisPoseLayout::FromSkeleton(*skeleton);
    } catch (const Error& e) {
      in.Fail(at, e.what());
    }
    model.skeleton = std::move(skeleton);
  }
  const Eigen::Index F = model.feature_size(), D = model.pose_size();
  switch (model.method) {
    case SynthesisMethod::kClusterRbf: {
      const std::uint32_t K = r.Count("cluster count", 1, kMaxParts);
      for (std::uint32_t j = 0; j < K; ++j) {
        RbfCluster c;
        const Eigen::Index P = r.Count("centre count", 1, kMaxDatabase);
        c.sensor_mean = r.Vector(F, "cluster sensor mean");
        c.centres = r.Matrix(F, P, "cluster centres");
        c.widths = r.Vector(P, "centre widths", 1e-6, kMaxValue);
        c.weights = r.Matrix(D, P, "RBF weights");
        c.pose_mean = r.Vector(D, "cluster pose mean");
        model.clusters.push_back(std::move(c));
      }
      break;
    }
    case SynthesisMethod::kExperts: {
      const std::uint32_t K = r.Count("expert count", 1, kMaxParts);
      for (std::uint32_t k = 0; k < K; ++k) {
        LinearExpert e;
        e.log_weight = r.Bounded("expert log weight", -1e4, 0.0);
        e.log_normaliser = r.Bounded("expert log normaliser");
        e.mean = r.Vector(F, "expert mean");
        e.inverse_variance = r.Vector(F, "expert inverse variance", 1e-12, 1e12);
        e.map = r.Matrix(D, F + 1, "expert map");
        model.experts.push_back(std::move(e));
      }
      break;
    }
    case SynthesisMethod::kLinear: model.linear_map = r.Matrix(D, F + 1, "linear map"); break;
    case SynthesisMethod::kNearest:
    case SynthesisMethod::kNeighbours: {
      model.neighbours = static_cast<int>(r.Count("neighbour count", 1, 64));
      const Eigen::Index P = r.Count("projection size", 0, 4096);
      if (P > 0) model.projection = r.Matrix(P, F, "feature projection");
      const Eigen::Index N = r.Count("database size", 1, kMaxDatabase);
      model.database_features = r.Matrix(P > 0 ? P : F, N, "database features").cast<float>();
      model.database_poses = r.Matrix(D, N, "database poses").cast<float>();
      const Eigen::Index G = r.Count("database reading rows", 0, 3 * kMaxSensors);
      if (G > 0) model.database_readings = r.Matrix(G, N, "database readings").cast<float>();
      break;
    }
  }
  if (in.remaining() != 8)
    in.Fail(in.position(), in.remaining() < 8 ? "the model runs into the checksum" : std::to_string(in.remaining() - 8) + " bytes after the model");
  if (std::string e = model.Validate(); !e.empty()) in.Fail(in.position(), e);
  return model;
}

SynthesisModel ReadSynthesisAssetFile(const std::string& path) { return ReadSynthesisAsset(ReadFileBytes(path), path); }

}  // namespace wavanim

#include "wavanim/pose_prior/prior_asset.h"

#include <cmath>
#include <cstring>

#include "wavanim/base/atomic_file.h"
#include "wavanim/base/binary_io.h"
#include "wavanim/base/text_scanner.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

namespace {

constexpr char kMagic[8] = {'W', 'A', 'V', 'P', 'R', 'I', 'O', 'R'};
constexpr std::uint32_t kHeaderBytes = 64;
constexpr std::uint32_t kFlagGaussian = 1;
constexpr std::uint32_t kFlagSkeleton = 2;  // the reserved u64 at byte 56 holds the section's size
constexpr std::uint32_t kMaxDimension = 4096, kMaxComponents = 100000, kMaxName = 256;

void WriteVector(ByteWriter& w, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) w.F64(v[i]);
}
void WriteMatrix(ByteWriter& w, const Eigen::MatrixXd& m) {  // column-major
  for (Eigen::Index i = 0; i < m.size(); ++i) w.F64(m.data()[i]);
}

}  // namespace

PriorAsset MakePriorAsset(const PoseSet& set, MfaModel mfa, double percentile, double margin) {
  std::vector<PoseDof> dofs = set.layout.dofs();
  const auto limits = DofLimits(set, percentile);
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    dofs[i].has_limits = true;
    dofs[i].lower = limits[i].first - margin;
    dofs[i].upper = limits[i].second + margin;
  }
  PriorAsset asset;
  asset.layout = PoseLayout::FromDofs(std::move(dofs));
  asset.mfa = std::move(mfa);
  asset.training_poses = static_cast<std::uint64_t>(set.poses.cols());
  return asset;
}

std::string WritePriorAsset(const PriorAsset& asset) {
  const MfaModel& mfa = asset.mfa;
  const int r = mfa.dimension(), K = mfa.component_count(), q = mfa.factor_count();
  if (asset.layout.size() != r) throw Error("prior asset: layout has " + std::to_string(asset.layout.size()) + " DOFs, model " + std::to_string(r));
  ByteWriter w;
  for (const char c : kMagic) w.U8(static_cast<std::uint8_t>(c));
  w.U32(kPriorFormatVersion);
  w.U32(kHeaderBytes);
  w.U64(0);  // total bytes, patched below
  w.U64(asset.layout.Hash());
  w.U32(static_cast<std::uint32_t>(r));
  w.U32(static_cast<std::uint32_t>(K));
  w.U32(static_cast<std::uint32_t>(q));
  w.U32((asset.gaussian ? kFlagGaussian : 0) | (asset.skeleton_section.empty() ? 0 : kFlagSkeleton));
  w.U64(asset.training_poses);
  w.U64(asset.skeleton_section.size());
  for (const PoseDof& dof : asset.layout.dofs()) {
    w.String(dof.joint);
    w.U8(static_cast<std::uint8_t>(dof.type));
    w.PadTo(8);
    w.F64(dof.lower);
    w.F64(dof.upper);
  }
  for (int k = 0; k < K; ++k) {
    const MfaComponent& c = mfa.components()[k];
    w.F64(c.weight);
    w.F64(mfa.log_det(k));
    WriteVector(w, c.mean);
    WriteVector(w, c.psi);
    WriteMatrix(w, c.factors);
  }
  if (asset.gaussian) {
    w.F64(asset.gaussian->log_det());
    WriteVector(w, asset.gaussian->mean());
    WriteMatrix(w, asset.gaussian->covariance());
  }
  if (!asset.skeleton_section.empty()) {
    for (const char c : asset.skeleton_section) w.U8(static_cast<std::uint8_t>(c));
    w.PadTo(8);
  }
  w.PatchU64(16, w.size() + 8);
  const std::uint32_t crc = Crc32(w.bytes().data(), w.size());
  w.U32(crc);
  w.U32(0);
  return std::move(w.bytes());
}

void WritePriorAssetFile(const PriorAsset& asset, const std::string& path) { WriteFileAtomically(path, WritePriorAsset(asset)); }

// Bounds on the stored parameters (see `bounded` below).
constexpr double kMaxPriorValue = 1e6;
constexpr double kMinPriorVariance = 1e-12;

PriorAsset ReadPriorAsset(std::string_view bytes, const std::string& file) {
  ByteReader in(bytes, file);
  if (bytes.size() < kHeaderBytes + 8) in.Fail(0, "too small for a .wprior file (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMagic, 8) != 0) in.Fail(0, "not a .wprior file (bad magic)");
  in.Skip(8, "magic");
  const std::uint32_t version = in.U32("version");
  if (version != kPriorFormatVersion)
    in.Fail(8, "format version " + std::to_string(version) + " is not supported (expected " + std::to_string(kPriorFormatVersion) + ")");
  if (in.U32("header size") != kHeaderBytes) in.Fail(12, "header size must be 64");
  const std::uint64_t total = in.U64("total size");
  if (total != bytes.size()) in.Fail(16, "total size " + std::to_string(total) + " but the file has " + std::to_string(bytes.size()) + " bytes (truncated?)");
  const std::uint64_t hash = in.U64("layout hash");
  const std::uint32_t r = in.U32("dimension"), K = in.U32("component count"), q = in.U32("factor count");
  const std::uint32_t flags = in.U32("flags");
  if (r < 1 || r > kMaxDimension) in.Fail(32, "dimension " + std::to_string(r) + " out of range");
  if (K < 1 || K > kMaxComponents) in.Fail(36, "component count " + std::to_string(K) + " out of range");
  if (q >= r) in.Fail(40, "factor count must be below the dimension");
  if (flags & ~(kFlagGaussian | kFlagSkeleton)) in.Fail(44, "unknown flags");
  // The arrays' size, known before reading any of them (no allocation from
  // untrusted counts before the size and checksum agree).
  const std::uint64_t component_bytes = 8ull * (2 + 2ull * r + std::uint64_t(r) * q) * K;
  const std::uint64_t gaussian_bytes = (flags & kFlagGaussian) ? 8ull * (1 + r + std::uint64_t(r) * r) : 0;
  std::uint64_t skeleton_bytes = 0;
  std::memcpy(&skeleton_bytes, bytes.data() + 56, 8);
  if (((flags & kFlagSkeleton) != 0) != (skeleton_bytes != 0)) in.Fail(56, "skeleton section size disagrees with the skeleton flag");
  if (skeleton_bytes > bytes.size()) in.Fail(56, "skeleton section larger than the file");
  const std::uint64_t skeleton_padded = (skeleton_bytes + 7) / 8 * 8;
  if (component_bytes + gaussian_bytes + skeleton_padded + kHeaderBytes + 8 > bytes.size()) in.Fail(36, "sizes in the header exceed the file");
  const std::uint32_t crc = Crc32(bytes.data(), bytes.size() - 8);
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 4);
  if (crc != stored) in.Fail(bytes.size() - 8, "checksum mismatch (the file is corrupt)");

  // Magnitudes a pose prior can have (radians, squared radians): finite but
  // larger values make the densities overflow to NaN in a solve.
  auto bounded = [&](const char* what, double lo, double hi) {
    const std::size_t at = in.position();
    const double v = in.Finite(what);
    if (!(v >= lo && v <= hi))
      in.Fail(at, std::string(what) + " " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  };
  PriorAsset asset;
  asset.training_poses = in.U64("training pose count");
  in.Skip(8, "skeleton section size");
  std::vector<PoseDof> dofs;
  for (std::uint32_t i = 0; i < r; ++i) {
    PoseDof dof;
    dof.joint = in.String("DOF joint name", kMaxName);
    const std::size_t at = in.position();
    const std::uint8_t type = in.U8("DOF type");
    if (type < static_cast<int>(ChannelType::kEulerX) || type > static_cast<int>(ChannelType::kEulerZ)) in.Fail(at, "DOF type must be an Euler channel");
    dof.type = static_cast<ChannelType>(type);
    in.Skip((8 - in.position() % 8) % 8, "padding");
    const std::size_t limits_at = in.position();
    dof.lower = bounded("DOF lower limit", -kMaxPriorValue, kMaxPriorValue);
    dof.upper = bounded("DOF upper limit", -kMaxPriorValue, kMaxPriorValue);
    if (dof.lower > dof.upper) in.Fail(limits_at, "DOF lower limit above upper limit");
    dof.has_limits = true;
    dofs.push_back(std::move(dof));
  }
  asset.layout = PoseLayout::FromDofs(std::move(dofs));
  if (asset.layout.Hash() != hash) in.Fail(24, "layout hash does not match the DOF table");
  if (in.remaining() != component_bytes + gaussian_bytes + skeleton_padded + 8) in.Fail(in.position(), "section sizes do not add up to the file size");

  auto read_vector = [&](Eigen::Index n, const char* what, double lo = -kMaxPriorValue, double hi = kMaxPriorValue) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = bounded(what, lo, hi);
    return v;
  };
  std::vector<MfaComponent> components;
  std::vector<std::pair<std::size_t, double>> stored_log_dets;
  double weight_sum = 0.0;
  for (std::uint32_t k = 0; k < K; ++k) {
    MfaComponent c;
    const std::size_t at = in.position();
    c.weight = in.Finite("component weight");
    if (!(c.weight > 0.0)) in.Fail(at, "component " + std::to_string(k) + " weight must be positive");
    weight_sum += c.weight;
    stored_log_dets.emplace_back(in.position(), in.Finite("component log-determinant"));
    c.mean = read_vector(r, "component mean");
    c.psi = read_vector(r, "component psi", kMinPriorVariance, kMaxPriorValue);
    c.factors.resize(r, q);
    for (Eigen::Index i = 0; i < c.factors.size(); ++i) c.factors.data()[i] = bounded("component factors", -kMaxPriorValue, kMaxPriorValue);
    components.push_back(std::move(c));
  }
  if (std::abs(weight_sum - 1.0) > 1e-9) in.Fail(kHeaderBytes, "component weights do not sum to 1");
  try {
    asset.mfa = MfaModel(std::move(components));
  } catch (const Error& e) {
    in.Fail(kHeaderBytes, e.what());
  }
  for (std::uint32_t k = 0; k < K; ++k) {
    const double expected = asset.mfa.log_det(static_cast<int>(k)), got = stored_log_dets[k].second;
    if (std::abs(expected - got) > 1e-8 * (1.0 + std::abs(expected)))
      in.Fail(stored_log_dets[k].first, "component " + std::to_string(k) + " log-determinant disagrees with its parameters");
  }
  if (flags & kFlagGaussian) {
    const std::size_t at = in.position();
    const double log_det = in.Finite("Gaussian log-determinant");
    Eigen::VectorXd mean = read_vector(r, "Gaussian mean");
    Eigen::MatrixXd cov(r, r);
    for (Eigen::Index i = 0; i < cov.size(); ++i) cov.data()[i] = bounded("Gaussian covariance", -kMaxPriorValue, kMaxPriorValue);
    if (!cov.isApprox(cov.transpose(), 1e-12)) in.Fail(at, "Gaussian covariance is not symmetric");
    try {
      asset.gaussian = GaussianPrior(std::move(mean), std::move(cov));
    } catch (const Error& e) {
      in.Fail(at, e.what());
    }
    if (std::abs(asset.gaussian->log_det() - log_det) > 1e-8 * (1.0 + std::abs(log_det)))
      in.Fail(at, "Gaussian log-determinant disagrees with its covariance");
  }
  if (skeleton_bytes) {
    const std::size_t at = in.position();
    asset.skeleton_section.assign(bytes.data() + at, static_cast<std::size_t>(skeleton_bytes));
    Skeleton skeleton;
    if (std::string e = ReadSkeletonSection({reinterpret_cast<const std::byte*>(asset.skeleton_section.data()), asset.skeleton_section.size()}, &skeleton);
        !e.empty())
      in.Fail(at, "skeleton section: " + e);
    try {
      if (!PoseLayout::FromSkeleton(skeleton).SameLayout(asset.layout)) in.Fail(at, "the skeleton's DOFs are not the prior's");
    } catch (const ImportError&) {
      throw;
    } catch (const Error& e) {
      in.Fail(at, "skeleton section: " + std::string(e.what()));
    }
    in.Skip(static_cast<std::size_t>(skeleton_padded), "skeleton section");
  }
  return asset;
}

bool PriorSkeleton(const PriorAsset& asset, Skeleton* out) {
  if (asset.skeleton_section.empty()) return false;
  Skeleton s;
  if (!ReadSkeletonSection({reinterpret_cast<const std::byte*>(asset.skeleton_section.data()), asset.skeleton_section.size()}, &s).empty()) return false;
  *out = std::move(s);
  return true;
}

PriorAsset ReadPriorAssetFile(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);  // the default input cap
  return ReadPriorAsset(bytes, path);
}

}  // namespace wavanim

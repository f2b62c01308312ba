#include "wavanim/pose_prior/mfa_em.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include <Eigen/Cholesky>

#include "wavanim/base/error.h"
#include "wavanim/pose_prior/symmetric_eigen.h"

namespace wavanim {

namespace {

constexpr Eigen::Index kBlock = 1024;

int ThreadCount(int requested) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return requested > 0 ? requested : hw;
}

// Runs fn(begin, end, t) on `threads` contiguous ranges of [0, n).
template <typename Fn>
void ParallelRanges(Eigen::Index n, int threads, Fn fn) {
  threads = static_cast<int>(std::max<Eigen::Index>(1, std::min<Eigen::Index>(threads, (n + kBlock - 1) / kBlock)));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    const Eigen::Index begin = n * t / threads, end = n * (t + 1) / threads;
    if (t + 1 == threads) {
      fn(begin, end, t);
    } else {
      pool.emplace_back([=, &fn] { fn(begin, end, t); });
    }
  }
  for (auto& th : pool) th.join();
}

// A small deterministic generator (splitmix64): the same numbers on every
// platform, unlike the standard distributions.
struct Random {
  std::uint64_t state;
  std::uint64_t Next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }
  Eigen::Index Index(Eigen::Index n) { return static_cast<Eigen::Index>(Uniform() * static_cast<double>(n)) % n; }
};

struct Statistics {
  Eigen::VectorXd s0;                // K: sum of responsibilities
  Eigen::MatrixXd s1;                // r x K: sum h x
  Eigen::MatrixXd sxx;               // r x K: sum h x^2 (diagonal of the scatter)
  Eigen::MatrixXd sxz;               // r x Kq: sum h x E[z]^T
  Eigen::VectorXd sz;                // Kq: sum h E[z]
  std::vector<Eigen::MatrixXd> szz;  // K x (q x q): sum h E[z] E[z]^T
  std::vector<Eigen::MatrixXd> szz_posterior;  // K x (q x q): sum h Cov[z | x] (filled by GroupedEStep)
  double log_likelihood = 0.0;
  double worst = std::numeric_limits<double>::infinity();
  Eigen::Index worst_index = 0;

  Statistics(int r, int K, int q)
      : s0(Eigen::VectorXd::Zero(K)), s1(Eigen::MatrixXd::Zero(r, K)), sxx(Eigen::MatrixXd::Zero(r, K)),
        sxz(Eigen::MatrixXd::Zero(r, static_cast<Eigen::Index>(K) * q)), sz(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(K) * q)),
        szz(K, Eigen::MatrixXd::Zero(q, q)), szz_posterior(K, Eigen::MatrixXd::Zero(q, q)) {}

  void Add(const Statistics& o) {
    s0 += o.s0;
    s1 += o.s1;
    sxx += o.sxx;
    sxz += o.sxz;
    sz += o.sz;
    for (std::size_t k = 0; k < szz.size(); ++k) szz[k] += o.szz[k];
    log_likelihood += o.log_likelihood;
    if (o.worst < worst) worst = o.worst, worst_index = o.worst_index;
  }
};

// E-step over columns [begin, end).
void Accumulate(const MfaModel& model, const Eigen::MatrixXd& poses, Eigen::Index begin, Eigen::Index end,
                bool with_statistics, Statistics& st) {
  const int K = model.component_count(), q = model.factor_count();
  Eigen::MatrixXd L, P, Z, ZR;
  for (Eigen::Index b = begin; b < end; b += kBlock) {
    const Eigen::Index nb = std::min(kBlock, end - b);
    const auto X = poses.middleCols(b, nb);
    model.ComponentLogDensities(X, L, P);
    for (Eigen::Index n = 0; n < nb; ++n) {
      const double m = L.col(n).maxCoeff();
      const double lse = m + std::log((L.col(n).array() - m).exp().sum());
      st.log_likelihood += lse;
      if (lse < st.worst) st.worst = lse, st.worst_index = b + n;
      L.col(n) = (L.col(n).array() - lse).exp().matrix();  // responsibilities
    }
    if (!with_statistics) continue;
    const Eigen::MatrixXd& R = L;
    st.s0 += R.rowwise().sum();
    st.s1.noalias() += X * R.transpose();
    st.sxx.noalias() += X.array().square().matrix() * R.transpose();
    if (q == 0) continue;
    Z.resize(static_cast<Eigen::Index>(K) * q, nb);
    ZR.resize(Z.rows(), nb);
    for (int k = 0; k < K; ++k) {
      const Eigen::Index row = static_cast<Eigen::Index>(k) * q;
      Z.middleRows(row, q).noalias() = model.posterior_factor_map(k) * P.middleRows(row, q);  // E[z | x]
      ZR.middleRows(row, q) = Z.middleRows(row, q).array().rowwise() * R.row(k).array();
      st.szz[k].noalias() += ZR.middleRows(row, q) * Z.middleRows(row, q).transpose();
    }
    st.sxz.noalias() += X * ZR.transpose();
    st.sz += ZR.rowwise().sum();
  }
}

Statistics EStep(const MfaModel& model, const Eigen::MatrixXd& poses, int threads, bool with_statistics) {
  threads = ThreadCount(threads);
  const int r = model.dimension(), K = model.component_count(), q = model.factor_count();
  std::vector<Statistics> parts(static_cast<std::size_t>(threads), Statistics(r, K, q));
  ParallelRanges(poses.cols(), threads, [&](Eigen::Index begin, Eigen::Index end, int t) {
    Accumulate(model, poses, begin, end, with_statistics, parts[static_cast<std::size_t>(t)]);
  });
  Statistics total = parts[0];
  for (std::size_t t = 1; t < parts.size(); ++t) total.Add(parts[t]);
  return total;
}

// The data of each pattern group: its measured rows of its poses.
struct GroupData {
  PatternGroup group;
  Eigen::MatrixXd copy;                   // measured DOFs x poses of the group, unless `whole`
  const Eigen::MatrixXd* whole = nullptr;  // a complete set: the poses themselves
  const Eigen::MatrixXd& X() const { return whole ? *whole : copy; }
};

// `poses` must outlive the groups (a complete set is not copied).
std::vector<GroupData> GroupPoses(const Eigen::MatrixXd& poses, const MeasuredDofs& measured) {
  std::vector<GroupData> out;
  if (measured.complete()) {
    GroupData d;
    d.group = GroupByPattern(measured, static_cast<int>(poses.rows()), poses.cols()).front();
    d.whole = &poses;
    out.push_back(std::move(d));
    return out;
  }
  for (PatternGroup& g : GroupByPattern(measured, static_cast<int>(poses.rows()), poses.cols())) {
    GroupData d;
    d.copy.resize(static_cast<Eigen::Index>(g.measured.size()), static_cast<Eigen::Index>(g.poses.size()));
    for (std::size_t j = 0; j < g.poses.size(); ++j)
      for (std::size_t i = 0; i < g.measured.size(); ++i)
        d.copy(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = poses(g.measured[i], g.poses[j]);
    d.group = std::move(g);
    out.push_back(std::move(d));
  }
  return out;
}

// The model's marginal on some DOFs: each component's rows of mu, A and Psi.
MfaModel Marginal(const MfaModel& model, const std::vector<int>& rows) {
  std::vector<MfaComponent> components;
  for (const MfaComponent& c : model.components()) {
    MfaComponent m;
    m.weight = c.weight;
    m.mean.resize(static_cast<Eigen::Index>(rows.size()));
    m.psi.resize(m.mean.size());
    m.factors.resize(m.mean.size(), c.factors.cols());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      m.mean[static_cast<Eigen::Index>(i)] = c.mean[rows[i]];
      m.psi[static_cast<Eigen::Index>(i)] = c.psi[rows[i]];
      m.factors.row(static_cast<Eigen::Index>(i)) = c.factors.row(rows[i]);
    }
    components.push_back(std::move(m));
  }
  return MfaModel(std::move(components));
}

// The E-step with unmeasured DOFs marginalised (Ghahramani & Jordan 1994):
// responsibilities and E[z] from each group's measured DOFs alone; an
// unmeasured x_i = mu_i + a_i z + e_i is latent with z, so its statistics are
// expectations, all linear in the group's sums of h, h E[z] and h E[z z^T]:
//   sum h E[x_i]        = mu_i S0 + a_i Sz
//   sum h E[x_i z^T]    = mu_i Sz^T + a_i Szz
//   sum h E[x_i^2]      = mu_i^2 S0 + 2 mu_i a_i Sz + a_i Szz a_i^T + psi_i S0
// with Szz = sum h E[z z^T] = S0 Cov[z | x_o] + sum h E[z] E[z]^T. The
// log-likelihood is that of the measured DOFs.
Statistics GroupedEStep(const MfaModel& model, const std::vector<GroupData>& groups, int threads) {
  const int r = model.dimension(), K = model.component_count(), q = model.factor_count();
  Statistics total(r, K, q);
  for (const GroupData& g : groups) {
    const bool complete = g.group.unmeasured.empty();
    const MfaModel marginal = complete ? MfaModel() : Marginal(model, g.group.measured);
    const MfaModel& m = complete ? model : marginal;
    const Statistics part = EStep(m, g.X(), threads, true);
    total.s0 += part.s0;
    total.sz += part.sz;
    total.log_likelihood += part.log_likelihood;
    if (part.worst < total.worst) total.worst = part.worst, total.worst_index = g.group.poses[static_cast<std::size_t>(part.worst_index)];
    if (complete && g.whole) {  // the common case: no scatter needed
      total.s1 += part.s1, total.sxx += part.sxx, total.sxz += part.sxz;
      for (int k = 0; k < K; ++k) total.szz[k] += part.szz[k], total.szz_posterior[k] += part.s0[k] * m.posterior_covariance(k);
      continue;
    }
    for (std::size_t i = 0; i < g.group.measured.size(); ++i) {
      const Eigen::Index row = g.group.measured[i], from = static_cast<Eigen::Index>(i);
      total.s1.row(row) += part.s1.row(from);
      total.sxx.row(row) += part.sxx.row(from);
      total.sxz.row(row) += part.sxz.row(from);
    }
    for (int k = 0; k < K; ++k) {
      const double s0 = part.s0[k];
      const Eigen::MatrixXd posterior = s0 * m.posterior_covariance(k);
      total.szz[k] += part.szz[k];
      total.szz_posterior[k] += posterior;
      if (complete) continue;
      const MfaComponent& c = model.components()[static_cast<std::size_t>(k)];
      const Eigen::Index zrow = static_cast<Eigen::Index>(k) * q;
      const Eigen::VectorXd sz = part.sz.segment(zrow, q);
      const Eigen::MatrixXd szz = posterior + part.szz[k];
      for (const int i : g.group.unmeasured) {
        const double mu = c.mean[i];
        const Eigen::RowVectorXd a = c.factors.row(i);
        const double a_sz = q ? a.dot(sz) : 0.0;
        total.s1(i, k) += mu * s0 + a_sz;
        if (q) total.sxz.block(i, zrow, 1, q) += mu * sz.transpose() + a * szz;
        total.sxx(i, k) += mu * mu * s0 + 2.0 * mu * a_sz + (q ? (a * szz).dot(a) : 0.0) + c.psi[i] * s0;
      }
    }
  }
  return total;
}

// Probabilistic PCA of a covariance: A = U_q (Lambda_q - sigma^2)^1/2, Psi = diag(C - A A^T), floored.
MfaComponent PpcaComponent(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance, int q, double weight,
                           const Eigen::VectorXd& floor) {
  const int r = static_cast<int>(mean.size());
  const SymmetricEigen eig = DecomposeSymmetric(covariance);  // descending
  double sigma2 = 0.0;
  for (int i = q; i < r; ++i) sigma2 += std::max(0.0, eig.values[i]);
  sigma2 = r > q ? sigma2 / (r - q) : 0.0;
  MfaComponent c;
  c.weight = weight;
  c.mean = mean;
  c.factors.resize(r, q);
  for (int j = 0; j < q; ++j) c.factors.col(j) = eig.vectors.col(j) * std::sqrt(std::max(0.0, eig.values[j] - sigma2));
  c.psi = (covariance.diagonal() - c.factors.rowwise().squaredNorm()).cwiseMax(floor);
  return c;
}

}  // namespace

Eigen::VectorXd VarianceFloor(const Eigen::MatrixXd& poses, const EmOptions& options) {
  const Eigen::VectorXd mean = poses.rowwise().mean();
  const Eigen::VectorXd variance = ((poses.colwise() - mean).array().square().rowwise().sum() /
                                    std::max<double>(1.0, static_cast<double>(poses.cols())))
                                       .matrix();
  return (variance * options.psi_floor_fraction).cwiseMax(options.psi_floor_absolute);
}

Eigen::VectorXd VarianceFloor(const Eigen::MatrixXd& poses, const MeasuredDofs& measured, const EmOptions& options) {
  if (measured.complete()) return VarianceFloor(poses, options);
  const int r = static_cast<int>(poses.rows());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(r), sum2 = Eigen::VectorXd::Zero(r), count = Eigen::VectorXd::Zero(r);
  for (Eigen::Index j = 0; j < poses.cols(); ++j)
    for (int i = 0; i < r; ++i)
      if (measured.Measured(j, i)) sum[i] += poses(i, j), count[i] += 1.0;
  const Eigen::VectorXd mean = sum.cwiseQuotient(count.cwiseMax(1.0));
  for (Eigen::Index j = 0; j < poses.cols(); ++j)
    for (int i = 0; i < r; ++i)
      if (measured.Measured(j, i)) sum2[i] += (poses(i, j) - mean[i]) * (poses(i, j) - mean[i]);
  return (sum2.cwiseQuotient(count.cwiseMax(1.0)) * options.psi_floor_fraction).cwiseMax(options.psi_floor_absolute);
}

Eigen::MatrixXd FillWithMeasuredMeans(const Eigen::MatrixXd& poses, const MeasuredDofs& measured) {
  if (measured.complete()) return poses;
  const int r = static_cast<int>(poses.rows());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(r), count = Eigen::VectorXd::Zero(r);
  for (Eigen::Index j = 0; j < poses.cols(); ++j)
    for (int i = 0; i < r; ++i)
      if (measured.Measured(j, i)) sum[i] += poses(i, j), count[i] += 1.0;
  const Eigen::VectorXd mean = sum.cwiseQuotient(count.cwiseMax(1.0));
  Eigen::MatrixXd filled = poses;
  for (Eigen::Index j = 0; j < poses.cols(); ++j)
    for (int i = 0; i < r; ++i)
      if (!measured.Measured(j, i)) filled(i, j) = mean[i];
  return filled;
}

MfaModel InitializeMfa(const Eigen::MatrixXd& poses, const EmOptions& options) {
  const int r = static_cast<int>(poses.rows()), K = options.components, q = options.factors;
  const Eigen::Index N = poses.cols();
  if (K < 1 || q < 0 || q >= r) throw Error("MFA: need 1 <= components and 0 <= factors < dimension");
  if (N < K) throw Error("MFA: " + std::to_string(N) + " poses are fewer than " + std::to_string(K) + " components");
  Random rng{options.seed};
  // Subsample for k-means.
  Eigen::Index m = std::min<Eigen::Index>(N, std::max(options.kmeans_sample, K));
  Eigen::MatrixXd sample(r, m);
  for (Eigen::Index i = 0; i < m; ++i) sample.col(i) = poses.col(m == N ? i : rng.Index(N));
  const Eigen::RowVectorXd sample_norms = sample.colwise().squaredNorm();

  auto assign = [&](const Eigen::MatrixXd& centers, const Eigen::MatrixXd& X, const Eigen::RowVectorXd& norms,
                    std::vector<int>& label) {
    Eigen::MatrixXd d = -2.0 * centers.transpose() * X;  // K x n
    d.colwise() += centers.colwise().squaredNorm().transpose();
    d.rowwise() += norms;
    double inertia = 0.0;
    label.resize(static_cast<std::size_t>(X.cols()));
    for (Eigen::Index n = 0; n < X.cols(); ++n) {
      Eigen::Index best;
      inertia += std::max(0.0, d.col(n).minCoeff(&best));
      label[static_cast<std::size_t>(n)] = static_cast<int>(best);
    }
    return inertia;
  };

  Eigen::MatrixXd best_centers;
  double best_inertia = std::numeric_limits<double>::infinity();
  for (int restart = 0; restart < std::max(1, options.kmeans_restarts); ++restart) {
    // k-means++ seeding: D^2 sampling.
    Eigen::MatrixXd centers(r, K);
    centers.col(0) = sample.col(rng.Index(m));
    Eigen::VectorXd d2 = (sample.colwise() - centers.col(0)).colwise().squaredNorm().transpose();
    for (int k = 1; k < K; ++k) {
      const double total = d2.sum();
      Eigen::Index pick = rng.Index(m);
      if (total > 0) {
        double u = rng.Uniform() * total;
        for (pick = 0; pick + 1 < m && (u -= d2[pick]) > 0; ++pick) {
        }
      }
      centers.col(k) = sample.col(pick);
      d2 = d2.cwiseMin((sample.colwise() - centers.col(k)).colwise().squaredNorm().transpose());
    }
    std::vector<int> label;
    double inertia = 0.0;
    for (int it = 0; it < std::max(1, options.kmeans_iterations); ++it) {
      inertia = assign(centers, sample, sample_norms, label);
      Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(r, K);
      Eigen::VectorXd counts = Eigen::VectorXd::Zero(K);
      for (Eigen::Index n = 0; n < m; ++n) {
        sums.col(label[static_cast<std::size_t>(n)]) += sample.col(n);
        counts[label[static_cast<std::size_t>(n)]] += 1.0;
      }
      for (int k = 0; k < K; ++k)
        if (counts[k] > 0) centers.col(k) = sums.col(k) / counts[k];  // an empty cluster keeps its centre
    }
    inertia = assign(centers, sample, sample_norms, label);
    if (inertia < best_inertia) best_inertia = inertia, best_centers = centers;
  }

  // Every pose to its nearest centre; per-cluster mean and covariance.
  std::vector<Eigen::MatrixXd> scatter(K, Eigen::MatrixXd::Zero(r, r));
  Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(r, K);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(K);
  std::vector<int> label;
  for (Eigen::Index b = 0; b < N; b += kBlock) {
    const Eigen::Index nb = std::min(kBlock, N - b);
    const Eigen::MatrixXd X = poses.middleCols(b, nb);
    assign(best_centers, X, X.colwise().squaredNorm(), label);
    for (Eigen::Index n = 0; n < nb; ++n) {
      const int k = label[static_cast<std::size_t>(n)];
      sums.col(k) += X.col(n);
      scatter[k].noalias() += X.col(n) * X.col(n).transpose();
      counts[k] += 1.0;
    }
  }
  const Eigen::VectorXd floor = VarianceFloor(poses, options);
  const Eigen::VectorXd global_mean = poses.rowwise().mean();
  Eigen::MatrixXd global_cov = Eigen::MatrixXd::Zero(r, r);
  for (int k = 0; k < K; ++k) global_cov += scatter[k];
  global_cov = global_cov / static_cast<double>(N) - global_mean * global_mean.transpose();
  std::vector<MfaComponent> components;
  for (int k = 0; k < K; ++k) {
    if (counts[k] < q + 2) {  // too few poses for a covariance: the global one, at the centre
      components.push_back(PpcaComponent(best_centers.col(k), global_cov, q, std::max(counts[k], 1.0), floor));
      continue;
    }
    const Eigen::VectorXd mean = sums.col(k) / counts[k];
    const Eigen::MatrixXd cov = scatter[k] / counts[k] - mean * mean.transpose();
    components.push_back(PpcaComponent(mean, cov, q, counts[k], floor));
  }
  return MfaModel(std::move(components));
}

namespace {

// One EM iteration over grouped poses (`filled`: the poses with unmeasured
// DOFs at their measured means, for re-seeding; `floor`: VarianceFloor).
MfaModel GroupedEmStep(const MfaModel& model, const Eigen::MatrixXd& filled, const std::vector<GroupData>& groups,
                       const Eigen::VectorXd& floor, const EmOptions& options, EmIteration* info) {
  const int r = model.dimension(), K = model.component_count(), q = model.factor_count();
  const Eigen::Index N = filled.cols();
  const Statistics st = GroupedEStep(model, groups, options.threads);
  const Eigen::MatrixXd& poses = filled;
  std::vector<MfaComponent> next;
  int reseeded = 0;
  for (int k = 0; k < K; ++k) {
    const double s0 = st.s0[k];
    MfaComponent c;
    if (!(s0 >= q + 2.0)) {
      // Lost its data: restart at the worst-explained pose with a broad,
      // factor-free covariance and a small weight.
      ++reseeded;
      c.weight = 1.0 / static_cast<double>(N);
      c.mean = poses.col(st.worst_index);
      c.factors = Eigen::MatrixXd::Zero(r, q);
      c.psi = (floor / options.psi_floor_fraction).cwiseMax(floor);
      next.push_back(std::move(c));
      continue;
    }
    const Eigen::Index row = static_cast<Eigen::Index>(k) * q;
    Eigen::MatrixXd left(r, q + 1);  // sum h x [E[z]; 1]^T
    left.leftCols(q) = st.sxz.middleCols(row, q);
    left.col(q) = st.s1.col(k);
    Eigen::MatrixXd right(q + 1, q + 1);  // sum h E[[z; 1][z; 1]^T]
    right.topLeftCorner(q, q) = st.szz_posterior[k] + st.szz[k];
    right.topRightCorner(q, 1) = st.sz.segment(row, q);
    right.bottomLeftCorner(1, q) = st.sz.segment(row, q).transpose();
    right(q, q) = s0;
    const Eigen::MatrixXd augmented = right.ldlt().solve(left.transpose()).transpose();  // [A mu], r x (q+1)
    c.weight = s0 / static_cast<double>(N);
    c.factors = augmented.leftCols(q);
    c.mean = augmented.col(q);
    c.psi = ((st.sxx.col(k).array() - (augmented.array() * left.array()).rowwise().sum()) / s0).matrix().cwiseMax(floor);
    next.push_back(std::move(c));
  }
  if (info) {
    info->mean_log_likelihood = st.log_likelihood / static_cast<double>(N);
    info->reseeded = reseeded;
  }
  return MfaModel(std::move(next));
}

}  // namespace

MfaModel EmStep(const MfaModel& model, const Eigen::MatrixXd& poses, const EmOptions& options, EmIteration* info) {
  return GroupedEmStep(model, poses, GroupPoses(poses, {}), VarianceFloor(poses, options), options, info);
}

MfaModel FitFactorAnalyzer(const Eigen::MatrixXd& poses, int factors, const Eigen::VectorXd& floor) {
  if (poses.cols() < 2 || factors < 0 || factors >= poses.rows()) throw Error("factor analyzer: too few poses or bad factor count");
  const Eigen::VectorXd mean = poses.rowwise().mean();
  const Eigen::MatrixXd centred = poses.colwise() - mean;
  const Eigen::MatrixXd cov = centred * centred.transpose() / static_cast<double>(poses.cols());
  return MfaModel({PpcaComponent(mean, cov, factors, 1.0, floor)});
}

MfaModel WithBackgroundComponent(const MfaModel& model, MfaComponent background, double weight) {
  if (!(weight > 0.0 && weight < 1.0)) throw Error("MFA: the background weight must be in (0, 1)");
  if (background.mean.size() != model.dimension() || background.factors.cols() != model.factor_count())
    throw Error("MFA: the background component's dimension or factor count differs from the model's");
  std::vector<MfaComponent> components = model.components();
  for (MfaComponent& c : components) c.weight *= 1.0 - weight;
  background.weight = weight;
  components.push_back(std::move(background));
  return MfaModel(std::move(components));
}

double MeanLogLikelihood(const MfaModel& model, const Eigen::MatrixXd& poses, int threads) {
  if (poses.cols() == 0) return 0.0;
  return EStep(model, poses, threads, false).log_likelihood / static_cast<double>(poses.cols());
}

double MeanLogLikelihood(const MfaModel& model, const Eigen::MatrixXd& poses, const MeasuredDofs& measured, int threads) {
  if (poses.cols() == 0) return 0.0;
  if (measured.complete()) return MeanLogLikelihood(model, poses, threads);
  double total = 0.0;
  for (const GroupData& g : GroupPoses(poses, measured)) {
    const MfaModel m = g.group.unmeasured.empty() ? model : Marginal(model, g.group.measured);
    total += EStep(m, g.X(), threads, false).log_likelihood;
  }
  return total / static_cast<double>(poses.cols());
}

Eigen::MatrixXd FillUnmeasured(const MfaModel& model, const Eigen::MatrixXd& poses, const MeasuredDofs& measured) {
  Eigen::MatrixXd filled = poses;
  if (measured.complete()) return filled;
  const int K = model.component_count(), q = model.factor_count();
  Eigen::MatrixXd L, P;
  for (const GroupData& g : GroupPoses(poses, measured)) {
    if (g.group.unmeasured.empty()) continue;
    const MfaModel m = Marginal(model, g.group.measured);
    m.ComponentLogDensities(g.X(), L, P);
    for (Eigen::Index n = 0; n < g.X().cols(); ++n) {
      const double top = L.col(n).maxCoeff();
      const Eigen::VectorXd h = (L.col(n).array() - top).exp().matrix() / (L.col(n).array() - top).exp().sum();
      const Eigen::Index column = g.group.poses[static_cast<std::size_t>(n)];
      for (const int i : g.group.unmeasured) filled(i, column) = 0.0;
      for (int k = 0; k < K; ++k) {
        const MfaComponent& c = model.components()[static_cast<std::size_t>(k)];
        Eigen::VectorXd z = Eigen::VectorXd::Zero(q);
        if (q) z = m.posterior_factor_map(k) * P.block(static_cast<Eigen::Index>(k) * q, n, q, 1);
        for (const int i : g.group.unmeasured) filled(i, column) += h[k] * (c.mean[i] + (q ? c.factors.row(i).dot(z) : 0.0));
      }
    }
  }
  return filled;
}

namespace {

// EM for one mixture from options.seed's k-means++ start (no background).
EmResult TrainOneMixture(const Eigen::MatrixXd& poses, const MeasuredDofs& measured, const EmOptions& options) {
  EmResult result;
  const Eigen::MatrixXd filled = FillWithMeasuredMeans(poses, measured);
  const std::vector<GroupData> groups = GroupPoses(poses, measured);
  const Eigen::VectorXd floor = VarianceFloor(poses, measured, options);
  result.model = InitializeMfa(filled, options);
  double previous = -std::numeric_limits<double>::infinity();
  for (int it = 0; it < options.max_iterations; ++it) {
    const auto start = std::chrono::steady_clock::now();
    EmIteration info;
    info.iteration = it;
    MfaModel next = GroupedEmStep(result.model, filled, groups, floor, options, &info);
    info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.history.push_back(info);
    if (options.progress) options.progress(info);
    const double change = std::abs(info.mean_log_likelihood - previous) / std::max(1.0, std::abs(info.mean_log_likelihood));
    previous = info.mean_log_likelihood;
    if (info.reseeded == 0 && change < options.tolerance) {
      result.converged = true;  // `model` is the one whose likelihood was measured
      break;
    }
    result.model = std::move(next);
  }
  return result;
}

}  // namespace

EmResult TrainMfa(const Eigen::MatrixXd& poses, const EmOptions& options) { return TrainMfa(poses, {}, options); }

EmResult TrainMfa(const Eigen::MatrixXd& poses, const MeasuredDofs& measured, const EmOptions& options) {
  if (!poses.allFinite()) throw Error("MFA: poses contain non-finite values");
  if (options.ensemble < 1) throw Error("MFA: the ensemble needs at least one member");
  EmResult result;
  if (options.ensemble == 1) {
    result = TrainOneMixture(poses, measured, options);
  } else {
    // Members from seeds seed, seed + 1, ...: the average of their densities
    // is one mixture of ensemble * K components, each weight divided by the
    // member count (docs/pose_prior.md#ensemble).
    std::vector<MfaComponent> components;
    result.converged = true;
    for (int m = 0; m < options.ensemble; ++m) {
      EmOptions member = options;
      member.seed = options.seed + static_cast<std::uint64_t>(m);
      EmResult one = TrainOneMixture(poses, measured, member);
      result.converged = result.converged && one.converged;
      result.history.insert(result.history.end(), one.history.begin(), one.history.end());
      for (MfaComponent c : one.model.components()) {
        c.weight /= options.ensemble;
        components.push_back(std::move(c));
      }
    }
    result.model = MfaModel(std::move(components));
  }
  if (options.background_weight > 0.0) {
    EmOptions single = options;
    single.components = 1;
    single.ensemble = 1;
    single.background_weight = 0.0;
    single.progress = nullptr;
    MfaComponent background = TrainOneMixture(poses, measured, single).model.components()[0];
    result.model = WithBackgroundComponent(result.model, std::move(background), options.background_weight);
  }
  return result;
}

}  // namespace wavanim

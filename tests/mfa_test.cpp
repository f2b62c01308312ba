// The MFA model and its EM training.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "wavanim/base/error.h"
#include "wavanim/pose_prior/mfa.h"
#include "wavanim/pose_prior/baselines.h"
#include "wavanim/pose_prior/mfa_em.h"

namespace wavanim {
namespace {

// A known mixture in r = 6 with K = 3 well-separated components, q = 2.
std::vector<MfaComponent> TrueComponents() {
  std::mt19937 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<MfaComponent> out;
  const double weights[3] = {0.5, 0.3, 0.2};
  for (int k = 0; k < 3; ++k) {
    MfaComponent c;
    c.weight = weights[k];
    c.mean = Eigen::VectorXd::Zero(6);
    c.mean[k] = 8.0;
    c.mean[k + 3] = -4.0 * k;
    c.factors.resize(6, 2);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 2; ++j) c.factors(i, j) = g(rng);
    c.psi = Eigen::VectorXd::Constant(6, 0.05 + 0.05 * k);
    out.push_back(c);
  }
  return out;
}

// n samples of the mixture; labels (if given) receives the component of each.
Eigen::MatrixXd Sample(const std::vector<MfaComponent>& components, int n, unsigned seed, std::vector<int>* labels = nullptr) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd X(6, n);
  for (int i = 0; i < n; ++i) {
    double pick = u(rng);
    std::size_t k = 0;
    while (k + 1 < components.size() && (pick -= components[k].weight) > 0) ++k;
    const MfaComponent& c = components[k];
    Eigen::VectorXd z(2), e(6);
    for (int j = 0; j < 2; ++j) z[j] = g(rng);
    for (int j = 0; j < 6; ++j) e[j] = g(rng) * std::sqrt(c.psi[j]);
    X.col(i) = c.mean + c.factors * z + e;
    if (labels) labels->push_back(static_cast<int>(k));
  }
  return X;
}

double DenseLogDensity(const MfaModel& model, const Eigen::VectorXd& x) {
  double total = 0.0;
  for (const MfaComponent& c : model.components()) {
    const Eigen::MatrixXd sigma = c.factors * c.factors.transpose() + Eigen::MatrixXd(c.psi.asDiagonal());
    const Eigen::VectorXd d = x - c.mean;
    const double maha = d.dot(sigma.inverse() * d);
    total += c.weight * std::exp(-0.5 * (x.size() * std::log(2 * M_PI) + std::log(sigma.determinant()) + maha));
  }
  return std::log(total);
}

// EM's log-likelihood never falls from one iteration to the next (except
// after a component is re-seeded), over more than ten iterations.
void ExpectLikelihoodRisesEveryIteration(const EmResult& result) {
  ASSERT_GT(result.history.size(), 10u);
  for (std::size_t i = 1; i < result.history.size(); ++i) {
    if (result.history[i - 1].reseeded) continue;
    EXPECT_GE(result.history[i].mean_log_likelihood, result.history[i - 1].mean_log_likelihood - 1e-10) << i;
  }
}

TEST(Mfa, WoodburyDensityMatchesDenseFormula) {
  const MfaModel model(TrueComponents());
  const Eigen::MatrixXd X = Sample(TrueComponents(), 20, 1);
  const Eigen::VectorXd log_p = model.LogDensity(X);
  MfaModel::Workspace w;
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(log_p[i], DenseLogDensity(model, X.col(i)), 1e-9);
    EXPECT_NEAR(-model.NegLogDensity(X.col(i), nullptr, w), log_p[i], 1e-9);
  }
}

TEST(Mfa, GradientMatchesFiniteDifferences) {
  const MfaModel model(TrueComponents());
  const Eigen::MatrixXd X = Sample(TrueComponents(), 10, 2);
  MfaModel::Workspace w;
  for (int i = 0; i < 10; ++i) {
    Eigen::VectorXd x = X.col(i) * 0.7;  // between components too
    Eigen::VectorXd g(6);
    model.NegLogDensity(x, &g, w);
    for (int d = 0; d < 6; ++d) {
      const double h = 1e-5;
      Eigen::VectorXd a = x, b = x;
      a[d] += h;
      b[d] -= h;
      const double numeric = (model.NegLogDensity(a, nullptr, w) - model.NegLogDensity(b, nullptr, w)) / (2 * h);
      EXPECT_NEAR(g[d], numeric, 1e-5 * (1 + std::abs(numeric))) << i << " " << d;
    }
  }
}

TEST(Mfa, FrozenResidualsReproduceTheGradient) {
  // With w_k frozen, E = 1/2 sum_k |sqrt(w_k) U_k (x - mu_k)|^2 has gradient
  // sum_k w_k Sigma_k^-1 (x - mu_k) = the gradient of -ln p at x.
  const MfaModel model(TrueComponents());
  const Eigen::MatrixXd X = Sample(TrueComponents(), 5, 6);
  MfaModel::Workspace w;
  for (int i = 0; i < 5; ++i) {
    const Eigen::VectorXd x = X.col(i) * 0.8;
    Eigen::VectorXd g(6), weights;
    model.NegLogDensity(x, &g, w);
    model.Responsibilities(x, weights, w);
    EXPECT_NEAR(weights.sum(), 1.0, 1e-12);
    Eigen::VectorXd from_residuals = Eigen::VectorXd::Zero(6);
    for (int k = 0; k < model.component_count(); ++k) {
      const Eigen::MatrixXd& u = model.precision_factor(k);
      const Eigen::VectorXd residual = std::sqrt(weights[k]) * u * (x - model.components()[k].mean);
      from_residuals += std::sqrt(weights[k]) * u.transpose() * residual;  // J^T r
    }
    EXPECT_LT((from_residuals - g).norm(), 1e-8 * (1 + g.norm()));
  }
}

TEST(MfaEm, RecoversAKnownMixture) {
  // The components are far apart (means 8 apart, spreads ~1.5), so every
  // sample's component is certain and the maximum-likelihood fit of each
  // component is, to within EM's convergence, the fit to the samples drawn from
  // it: the learned weights and means are compared with those samples'
  // fractions and means (bounds far below the sampling noise of a mean, ~0.1),
  // the learned covariances with the true ones (the sampling noise of a
  // covariance from 600-1 500 samples is ~5 %).
  const auto truth = TrueComponents();
  std::vector<int> labels;
  const int n = 3000;
  const Eigen::MatrixXd X = Sample(truth, n, 3, &labels);
  EmOptions options;
  options.components = 3;
  options.factors = 2;
  options.max_iterations = 200;
  options.tolerance = 1e-8;
  options.threads = 2;
  options.psi_floor_absolute = 1e-6;
  const EmResult result = TrainMfa(X, options);
  ASSERT_EQ(result.model.component_count(), 3);
  for (int k = 0; k < 3; ++k) {
    const MfaComponent& t = truth[k];
    Eigen::VectorXd sample_mean = Eigen::VectorXd::Zero(6);
    int count = 0;
    for (int i = 0; i < n; ++i)
      if (labels[i] == k) sample_mean += X.col(i), ++count;
    sample_mean /= count;
    // The learned component nearest this true mean.
    int best = 0;
    for (int j = 1; j < 3; ++j)
      if ((result.model.components()[j].mean - t.mean).norm() < (result.model.components()[best].mean - t.mean).norm()) best = j;
    const MfaComponent& c = result.model.components()[best];
    EXPECT_LT((c.mean - sample_mean).norm(), 1e-2) << k;  // EM converges slowly along the factors
    EXPECT_NEAR(c.weight, static_cast<double>(count) / n, 1e-4) << k;
    const Eigen::MatrixXd s_true = t.factors * t.factors.transpose() + Eigen::MatrixXd(t.psi.asDiagonal());
    const Eigen::MatrixXd s = c.factors * c.factors.transpose() + Eigen::MatrixXd(c.psi.asDiagonal());
    EXPECT_LT((s - s_true).norm() / s_true.norm(), 0.1) << k;
  }
}

TEST(MfaEm, BackgroundComponentBoundsTheDensityFromBelow) {
  const auto truth = TrueComponents();
  const Eigen::MatrixXd X = Sample(truth, 2000, 8);
  const MfaModel mfa(truth);
  const double w = 0.2;
  const Eigen::VectorXd floor = Eigen::VectorXd::Constant(6, 1e-6);
  const MfaModel global = FitFactorAnalyzer(X, 2, floor);
  const MfaModel defensive = WithBackgroundComponent(mfa, global.components()[0], w);
  ASSERT_EQ(defensive.component_count(), 4);
  double total = 0.0;
  for (const MfaComponent& c : defensive.components()) total += c.weight;
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(defensive.components()[3].weight, w, 1e-12);
  EXPECT_LT((defensive.components()[3].mean - X.rowwise().mean()).norm(), 1e-9);
  // p = (1 - w) p_mfa + w p_global >= each part, also far from every cluster.
  Eigen::MatrixXd Y(6, 3);
  Y.col(0) = X.col(0);
  Y.col(1) = Eigen::VectorXd::Constant(6, 3.0);
  Y.col(2) = Eigen::VectorXd::Constant(6, -20.0);
  const Eigen::VectorXd p = defensive.LogDensity(Y), pm = mfa.LogDensity(Y), pg = global.LogDensity(Y);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(p[i], std::log(1 - w) + pm[i] - 1e-9) << i;
    EXPECT_GE(p[i], std::log(w) + pg[i] - 1e-9) << i;
    EXPECT_LE(p[i], std::max(pm[i], pg[i]) + 1e-9) << i;
  }
  EXPECT_THROW(WithBackgroundComponent(mfa, global.components()[0], 1.0), Error);
  EXPECT_THROW(WithBackgroundComponent(mfa, FitFactorAnalyzer(X, 1, floor).components()[0], w), Error);  // another q
}

TEST(MfaEm, LogLikelihoodNeverDecreases) {
  const Eigen::MatrixXd X = Sample(TrueComponents(), 4000, 4);
  EmOptions options;
  options.components = 6;  // more than the truth: harder, overlapping components
  options.factors = 2;
  options.max_iterations = 60;
  options.tolerance = 0;
  options.kmeans_restarts = 1;
  options.kmeans_iterations = 2;
  const EmResult result = TrainMfa(X, options);
  ExpectLikelihoodRisesEveryIteration(result);
  EXPECT_GT(result.history.back().mean_log_likelihood, result.history.front().mean_log_likelihood);
}

TEST(MfaEm, DeterministicForSeedAndThreads) {
  const Eigen::MatrixXd X = Sample(TrueComponents(), 3000, 5);
  EmOptions options;
  options.components = 4;
  options.factors = 2;
  options.max_iterations = 10;
  options.threads = 2;
  const EmResult a = TrainMfa(X, options), b = TrainMfa(X, options);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(a.model.components()[k].mean, b.model.components()[k].mean);
    EXPECT_EQ(a.model.components()[k].factors, b.model.components()[k].factors);
    EXPECT_EQ(a.model.components()[k].psi, b.model.components()[k].psi);
  }
  options.seed = 2;
  const EmResult c = TrainMfa(X, options);
  EXPECT_NE(a.history[0].mean_log_likelihood, c.history[0].mean_log_likelihood);
}

// An ensemble is the average of its members' densities, one mixture of R K
// components: log p = log((p_seed + p_seed+1) / 2) at any point.
TEST(MfaEm, EnsembleIsTheAverageOfItsMembers) {
  const Eigen::MatrixXd X = Sample(TrueComponents(), 2000, 6);
  EmOptions options;
  options.components = 5;  // more than the truth: the members' optima differ
  options.factors = 2;
  options.max_iterations = 15;
  options.threads = 2;
  options.kmeans_restarts = 1;
  const MfaModel first = TrainMfa(X, options).model;
  options.seed = 2;
  const MfaModel second = TrainMfa(X, options).model;
  options.seed = 1;
  options.ensemble = 2;
  const EmResult ensemble = TrainMfa(X, options);
  ASSERT_EQ(ensemble.model.component_count(), 10);
  double total = 0.0;
  for (const MfaComponent& c : ensemble.model.components()) total += c.weight;
  EXPECT_NEAR(total, 1.0, 1e-12);
  Eigen::MatrixXd Y(6, 3);
  Y.col(0) = X.col(0);
  Y.col(1) = X.col(1000);
  Y.col(2) = Eigen::VectorXd::Constant(6, 3.0);
  const Eigen::VectorXd pe = ensemble.model.LogDensity(Y), p1 = first.LogDensity(Y), p2 = second.LogDensity(Y);
  double members_differ = 0.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(pe[i], std::log(0.5 * (std::exp(p1[i]) + std::exp(p2[i]))), 1e-9) << i;
    members_differ = std::max(members_differ, std::abs(p1[i] - p2[i]));
  }
  EXPECT_GT(members_differ, 1e-6);  // two seeds, two optima: the test compares something
  options.ensemble = 0;
  EXPECT_THROW(TrainMfa(X, options), Error);
}

// Unmeasured DOFs (docs/pose_prior.md#unmeasured-dofs): a third of the poses
// lack DOFs 1 and 4 (pattern 1) and a sixth lack DOF 5 (pattern 2), at random.
MeasuredDofs HideSome(Eigen::MatrixXd& X, unsigned seed, double hidden_value) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  MeasuredDofs m;
  m.patterns = {std::vector<bool>(6, true), {true, false, true, true, false, true}, {true, true, true, true, true, false}};
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const double pick = u(rng);
    const int p = pick < 1.0 / 3 ? 1 : pick < 0.5 ? 2 : 0;
    m.pattern_of_pose.push_back(p);
    for (int i = 0; i < 6; ++i)
      if (!m.patterns[static_cast<std::size_t>(p)][static_cast<std::size_t>(i)]) X(i, j) = hidden_value;
  }
  return m;
}

TEST(MfaEmUnmeasured, MarginalLikelihoodIsTheDenseMarginal) {
  // MeanLogLikelihood with unmeasured DOFs equals ln N(x_o; mu_o, Sigma_oo)
  // summed over the components, from the dense covariance.
  const MfaModel model(TrueComponents());
  Eigen::MatrixXd X = Sample(TrueComponents(), 40, 11);
  const Eigen::MatrixXd full = X;
  const MeasuredDofs m = HideSome(X, 12, 1e3);  // the hidden values must not matter
  double expected = 0.0;
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    std::vector<int> o;
    for (int i = 0; i < 6; ++i)
      if (m.Measured(j, i)) o.push_back(i);
    double p = 0.0;
    for (const MfaComponent& c : model.components()) {
      const Eigen::MatrixXd sigma = (c.factors * c.factors.transpose() + Eigen::MatrixXd(c.psi.asDiagonal()))(o, o);
      const Eigen::VectorXd d = full.col(j)(o) - c.mean(o);
      const double quad = d.dot(sigma.llt().solve(d));
      p += c.weight * std::exp(-0.5 * (static_cast<double>(o.size()) * std::log(2 * M_PI) + std::log(sigma.determinant()) + quad));
    }
    expected += std::log(p);
  }
  EXPECT_NEAR(MeanLogLikelihood(model, X, m, 1), expected / static_cast<double>(X.cols()), 1e-9);
  EXPECT_NEAR(MeanLogLikelihood(model, full, {}, 1), MeanLogLikelihood(model, full, 1), 1e-12);
}

TEST(MfaEmUnmeasured, LogLikelihoodNeverDecreases) {
  Eigen::MatrixXd X = Sample(TrueComponents(), 4000, 13);
  const MeasuredDofs m = HideSome(X, 14, 0.0);
  EmOptions options;
  options.components = 5;
  options.factors = 2;
  options.max_iterations = 40;
  options.tolerance = 0;
  options.kmeans_restarts = 1;
  options.kmeans_iterations = 2;
  const EmResult result = TrainMfa(X, m, options);
  ExpectLikelihoodRisesEveryIteration(result);
  // The reported likelihood is the measured DOFs' one of the model that entered the last iteration.
  EXPECT_GT(result.history.back().mean_log_likelihood, result.history.front().mean_log_likelihood);
}

TEST(MfaEmUnmeasured, MarginalisingRecoversWhatZeroFillingLoses) {
  // Trained on the same poses with DOFs hidden, the marginalising EM is
  // nearly as good on complete held-out poses as EM on the complete poses;
  // reading the hidden DOFs as zeros (what a retargeted rest pose gives) is
  // far worse.
  const auto truth = TrueComponents();
  const Eigen::MatrixXd complete = Sample(truth, 3000, 15), held = Sample(truth, 2000, 16);
  Eigen::MatrixXd hidden = complete;
  const MeasuredDofs m = HideSome(hidden, 17, 0.0);
  EmOptions options;
  options.components = 3;
  options.factors = 2;
  options.max_iterations = 150;
  options.threads = 2;
  options.psi_floor_absolute = 1e-6;
  const double ll_complete = MeanLogLikelihood(TrainMfa(complete, options).model, held, 1);
  const double ll_marginal = MeanLogLikelihood(TrainMfa(hidden, m, options).model, held, 1);
  const double ll_zeros = MeanLogLikelihood(TrainMfa(hidden, options).model, held, 1);
  EXPECT_GT(ll_marginal, ll_complete - 0.05);
  EXPECT_GT(ll_marginal, ll_zeros + 1.0);
  // The conditional-mean fill puts the hidden values near the true ones
  // (within the components' noise), the zeros far off.
  const MfaModel model = TrainMfa(hidden, m, options).model;
  const Eigen::MatrixXd filled = FillUnmeasured(model, hidden, m);
  double err_fill = 0.0, err_zero = 0.0;
  int count = 0;
  for (Eigen::Index j = 0; j < hidden.cols(); ++j)
    for (int i = 0; i < 6; ++i)
      if (!m.Measured(j, i)) err_fill += std::abs(filled(i, j) - complete(i, j)), err_zero += std::abs(complete(i, j)), ++count;
    else EXPECT_EQ(filled(i, j), hidden(i, j));
  EXPECT_LT(err_fill / count, 0.5 * err_zero / count);
}

TEST(MfaEmUnmeasured, GaussianByEmMatchesTheCompleteFit) {
  // Missing at random, the maximum-likelihood Gaussian of the measured values
  // estimates the same mean and covariance as the complete data's; the zero
  // fill shrinks the hidden DOFs' means and variances.
  const Eigen::MatrixXd complete = Sample(TrueComponents(), 6000, 18);
  Eigen::MatrixXd hidden = complete;
  const MeasuredDofs m = HideSome(hidden, 19, 0.0);
  const Eigen::VectorXd floor = Eigen::VectorXd::Zero(6);
  const GaussianPrior whole = GaussianPrior::Fit(complete, floor), em = GaussianPrior::Fit(hidden, m, floor);
  const GaussianPrior zeros = GaussianPrior::Fit(hidden, floor);
  const double scale = whole.covariance().norm();
  EXPECT_LT((em.covariance() - whole.covariance()).norm() / scale, 0.05);
  EXPECT_LT((em.mean() - whole.mean()).norm(), 0.1);
  EXPECT_GT((zeros.covariance() - whole.covariance()).norm() / scale, 0.15);
  // Its log-density of a pose's measured DOFs is that of the marginal.
  const Eigen::VectorXd ld = em.LogDensity(hidden, m);
  for (Eigen::Index j = 0; j < 5; ++j) {
    std::vector<int> o;
    for (int i = 0; i < 6; ++i)
      if (m.Measured(j, i)) o.push_back(i);
    const GaussianPrior marginal(Eigen::VectorXd(em.mean()(o)), Eigen::MatrixXd(em.covariance()(o, o)));
    EXPECT_NEAR(ld[j], marginal.LogDensity(Eigen::VectorXd(hidden.col(j)(o)))[0], 1e-9) << j;
  }
}

TEST(MfaEm, RejectsTooFewPoses) {
  EmOptions options;
  options.components = 10;
  options.factors = 2;
  EXPECT_THROW(TrainMfa(Eigen::MatrixXd::Zero(6, 5), options), std::exception);
}

}  // namespace
}  // namespace wavanim

#include "wavanim/ik/bounded_lm.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>

namespace wavanim {

const char* LmStatusName(LmStatus status) {
  switch (status) {
    case LmStatus::kConverged: return "converged";
    case LmStatus::kSmallStep: return "small step";
    case LmStatus::kIterationCap: return "iteration cap";
    case LmStatus::kTimeBudget: return "time budget";
  }
  return "unknown";
}

namespace {

// Solves A d = b for the symmetric positive-definite top-left m x m block of
// `a` (lower triangle read, overwritten by its Cholesky factor L), b in
// place. False if A is not positive definite. Unblocked: at the poser's
// sizes (30-100 free channels) this beats Eigen's blocked factorisation, and
// it works in the workspace with no copy.
bool CholeskySolveInPlace(Eigen::MatrixXd& a, Eigen::Index m, Eigen::Ref<Eigen::VectorXd> b) {
  // Left-looking: column j minus its products with the finished columns (one
  // matrix-vector product, Eigen's vectorised kernel), then scaled.
  for (Eigen::Index j = 0; j < m; ++j) {
    if (j > 0) a.col(j).segment(j, m - j).noalias() -= a.block(j, 0, m - j, j) * a.row(j).head(j).transpose();
    const double d = a(j, j);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    a(j, j) = std::sqrt(d);
    a.col(j).segment(j + 1, m - j - 1) /= a(j, j);
  }
  const auto l = a.topLeftCorner(m, m).triangularView<Eigen::Lower>();
  l.solveInPlace(b);
  l.transpose().solveInPlace(b);
  return true;
}

}  // namespace

LmResult SolveBoundedLm(BoundedProblem& problem, Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const LmOptions& options, LmWorkspace& w) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Index n = x.size();
  w.gradient.resize(n);
  w.hessian.resize(n, n);
  w.step.resize(n);
  w.candidate.resize(n);
  w.free.resize(n);
  w.solution.resize(n);
  w.system.resize(n, n);
  x = x.cwiseMax(lower).cwiseMin(upper);

  LmResult result;
  double energy = problem.Evaluate(x, &w.gradient, &w.hessian);
  result.initial_energy = energy;
  double mu = -1.0, nu = 2.0;
  bool fresh = true;  // gradient and hessian belong to x
  for (result.iterations = 0; result.iterations < options.max_iterations; ++result.iterations) {
    if (options.time_budget_ms > 0 &&
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() > options.time_budget_ms) {
      result.status = LmStatus::kTimeBudget;
      break;
    }
    if (!fresh) {
      problem.Evaluate(x, &w.gradient, &w.hessian);
      fresh = true;
    }
    // Free variables, and the projected gradient's size.
    Eigen::Index m = 0;
    double projected = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double g = w.gradient[i];
      const bool held = (x[i] <= lower[i] && g > 0) || (x[i] >= upper[i] && g < 0);
      if (!held) {
        w.free[m++] = static_cast<int>(i);
        projected = std::max(projected, std::abs(g));
      }
    }
    if (projected <= options.gradient_tolerance || m == 0) {
      result.status = LmStatus::kConverged;
      break;
    }
    if (mu < 0) {
      double max_diag = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) max_diag = std::max(max_diag, w.hessian(i, i));
      mu = options.initial_damping * std::max(max_diag, 1e-12);
    }
    // (H_FF + mu D_FF) d_F = -g_F (the lower triangle is all the solver reads)
    for (Eigen::Index b = 0; b < m; ++b) {
      w.solution[b] = -w.gradient[w.free[b]];
      for (Eigen::Index a = b; a < m; ++a) w.system(a, b) = w.hessian(w.free[a], w.free[b]);
      w.system(b, b) += mu * std::max(w.hessian(w.free[b], w.free[b]), 1e-9);
    }
    if (!CholeskySolveInPlace(w.system, m, w.solution.head(m))) {  // not positive definite (H indefinite, tiny mu): damp harder
      mu *= nu;
      nu *= 2.0;
      continue;
    }
    w.step.setZero();
    for (Eigen::Index a = 0; a < m; ++a) w.step[w.free[a]] = w.solution[a];
    w.candidate = (x + w.step).cwiseMax(lower).cwiseMin(upper);
    w.step = w.candidate - x;  // the projected step
    if (w.step.norm() <= options.step_tolerance * (x.norm() + options.step_tolerance)) {
      result.status = LmStatus::kSmallStep;
      break;
    }
    const double predicted = -(w.gradient.dot(w.step) + 0.5 * w.step.dot(w.hessian * w.step));
    const double candidate_energy = problem.Evaluate(w.candidate, nullptr, nullptr);
    const double actual = energy - candidate_energy;
    if (actual > 0 && std::isfinite(candidate_energy)) {
      x = w.candidate;
      energy = candidate_energy;
      fresh = false;
      ++result.accepted;
      const double rho = predicted > 0 ? actual / predicted : 1.0;
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (actual <= options.energy_tolerance * std::abs(energy + actual)) {
        result.status = LmStatus::kConverged;
        ++result.iterations;
        break;
      }
    } else {
      mu *= nu;
      nu *= 2.0;
      if (!(mu < 1e30)) {
        result.status = LmStatus::kSmallStep;
        break;
      }
    }
  }
  result.final_energy = energy;
  return result;
}

}  // namespace wavanim

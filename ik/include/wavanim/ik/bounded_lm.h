// Levenberg-Marquardt with box constraints, on normal equations
// (docs/poser.md#solver). Our own implementation on Eigen (levmar is GPL).
//
// The problem supplies the true energy E(x) and, at the current point, its
// gradient g and a Gauss-Newton matrix H (J^T J of the residuals; for the
// mixture prior, the frozen-responsibility form). Each iteration:
//   free set   F = { i : not (x_i at a bound and the gradient pushes outward) }
//   step       (H_FF + mu diag(H_FF)) d_F = -g_F,   d_i = 0 outside F
//   candidate  x' = clamp(x + d, lower, upper)           (projection)
//   accept     if E(x') < E(x); mu shrinks by max(1/3, 1 - (2 rho - 1)^3)
//   reject     otherwise; mu grows by nu, nu doubles
// with rho = (E(x) - E(x')) / (predicted decrease of the quadratic model).
// Iterates are always inside the box; the energy never increases over
// accepted steps. Stops on a small projected gradient, a small step, an
// accepted step that gains less than energy_tolerance * E, the iteration cap
// or the time budget.
#pragma once

#include <Eigen/Core>

namespace wavanim {

class BoundedProblem {
 public:
  virtual ~BoundedProblem() = default;
  // E(x). When `gradient` and `gauss_newton` are not null, also fills them at x
  // (they are pre-sized n and n x n).
  virtual double Evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* gradient, Eigen::MatrixXd* gauss_newton) = 0;
};

enum class LmStatus { kConverged, kSmallStep, kIterationCap, kTimeBudget };
const char* LmStatusName(LmStatus status);

struct LmOptions {
  // Iterations past 50 did not change the held-out errors (eval-poser
  // --folds, 2 147 poses: six points mfa 4.26 / 4.27 cm at 100 / 50, six2d
  // 14.98 / 14.96) but made the slowest tenth of screen solves (they hit the
  // cap) twice as slow: six2d p99 2.5-3.3 -> 1.4 ms.
  int max_iterations = 50;
  double time_budget_ms = 0.0;          // 0: no budget
  double gradient_tolerance = 1e-9;     // on the projected gradient, infinity norm
  double step_tolerance = 1e-12;        // relative to |x|
  // Converged when an accepted step gains less than this, relative to E. On
  // held-out CMU poses (eval-poser --folds, 200 poses per fold) 1e-5 gave the
  // joint errors of 1e-10 (six points, mfa 4.089 against 4.089 cm; six2d
  // 15.31 against 15.37) in a third of the iterations (median 9 against 29);
  // with three starts per solve (150 poses per fold, six points) 1e-3 gave
  // those of 1e-5 (mfa 3.54 against 3.55 cm, ppca 3.79 against 3.86, ik
  // 5.16 against 5.15) in 0.83 against 1.07 ms per cold solve (median).
  double energy_tolerance = 1e-3;
  // mu0 as a fraction of max diag(H). Small: the poser's Gauss-Newton model is
  // good near the start (warm drags, component-mean starts), and on held-out
  // CMU poses 1e-7 gave both lower joint errors and fewer iterations than 1e-3
  // (eval-poser six points: mfa 3.65 against 4.20 cm, 0.51 against 0.69 ms).
  double initial_damping = 1e-7;
};

struct LmResult {
  LmStatus status = LmStatus::kIterationCap;
  int iterations = 0;
  int accepted = 0;
  double initial_energy = 0.0;
  double final_energy = 0.0;
};

// Reusable buffers: with one per solver, iterations allocate nothing once
// the sizes are set.
struct LmWorkspace {
  Eigen::VectorXd gradient, step, candidate, solution;
  Eigen::MatrixXd hessian, system;  // system: the damped free block, then its Cholesky factor (lower)
  Eigen::VectorXi free;
};

// `x` starts inside or is projected into [lower, upper] and ends at the
// solution.
LmResult SolveBoundedLm(BoundedProblem& problem, Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const LmOptions& options, LmWorkspace& workspace);

}  // namespace wavanim

#pragma once
// Eigen-decomposition of a symmetric matrix, largest eigenvalue first.
//
// The PCA codec baseline, the PCA/PPCA priors and the MFA initialisation all
// need the principal axes of a covariance. Eigen's SelfAdjointEigenSolver is
// the costliest template in the project to compile (about 14 s per
// translation unit under the sanitizers), so it is instantiated once, here.
#include <Eigen/Core>

namespace wavanim {

struct SymmetricEigen {
  Eigen::VectorXd values;   // descending
  Eigen::MatrixXd vectors;  // column j belongs to values[j], unit length
};

// a must be square and symmetric (only its lower triangle is read). Throws
// wavanim::Error when the matrix is not square or the solver fails (NaN input).
SymmetricEigen DecomposeSymmetric(const Eigen::MatrixXd& a);

}  // namespace wavanim

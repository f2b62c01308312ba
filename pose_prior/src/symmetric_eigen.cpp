#include "wavanim/pose_prior/symmetric_eigen.h"

#include <Eigen/Eigenvalues>

#include "wavanim/base/error.h"

namespace wavanim {

SymmetricEigen DecomposeSymmetric(const Eigen::MatrixXd& a) {
  if (a.rows() != a.cols()) throw Error("symmetric eigen-decomposition: the matrix is not square");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(a);
  if (solver.info() != Eigen::Success) throw Error("symmetric eigen-decomposition: the solver did not converge (non-finite input?)");
  // Eigen returns ascending eigenvalues: reverse both.
  SymmetricEigen out;
  out.values = solver.eigenvalues().reverse();
  out.vectors = solver.eigenvectors().rowwise().reverse();
  return out;
}

}  // namespace wavanim

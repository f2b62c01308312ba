#include "wavanim/synthesis/embedding.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>

#include "wavanim/base/error.h"

namespace wavanim {

namespace {

// The k nearest other columns of X for every column (k x N), nearest first;
// ties by index, so the result does not depend on the block size.
Eigen::MatrixXi NearestNeighbours(const Eigen::MatrixXd& X, int k) {
  const Eigen::Index N = X.cols();
  const Eigen::VectorXd norms = X.colwise().squaredNorm().transpose();
  Eigen::MatrixXi out(k, N);
  constexpr Eigen::Index kBlock = 256;
  std::vector<int> order(static_cast<std::size_t>(N));
  for (Eigen::Index begin = 0; begin < N; begin += kBlock) {
    const Eigen::Index width = std::min(kBlock, N - begin);
    const Eigen::MatrixXd gram = X.transpose() * X.middleCols(begin, width);  // N x width
    for (Eigen::Index b = 0; b < width; ++b) {
      const Eigen::Index i = begin + b;
      auto distance = [&](int j) { return norms[j] - 2.0 * gram(j, b); };
      std::iota(order.begin(), order.end(), 0);
      std::swap(order[static_cast<std::size_t>(i)], order.back());  // the point itself is not its neighbour
      std::partial_sort(order.begin(), order.begin() + k, order.end() - 1, [&](int a, int c) {
        const double da = distance(a), dc = distance(c);
        return da < dc || (da == dc && a < c);
      });
      for (int n = 0; n < k; ++n) out(n, i) = order[static_cast<std::size_t>(n)];
    }
  }
  return out;
}

void Standardise(Eigen::MatrixXd& Y) {
  for (Eigen::Index r = 0; r < Y.rows(); ++r) {
    auto row = Y.row(r);
    row.array() -= row.mean();
    const double sd = std::sqrt(row.squaredNorm() / std::max<Eigen::Index>(1, Y.cols() - 1));
    if (sd > 0.0) row /= sd;
    // A fixed sign (the first nonzero entry positive): eigenvectors are only defined up to it.
    for (Eigen::Index c = 0; c < Y.cols(); ++c)
      if (std::abs(row[c]) > 1e-12) {
        if (row[c] < 0.0) row = -row;
        break;
      }
  }
}

}  // namespace

Eigen::MatrixXd LocallyLinearEmbedding(const Eigen::MatrixXd& X, const LleOptions& o) {
  const Eigen::Index N = X.cols();
  const int k = o.neighbours, d = o.dimensions;
  if (k < 1 || d < 1 || N <= k + d + 1) throw Error("LLE: need more points than neighbours + dimensions + 1 (" + std::to_string(N) + " points)");
  const Eigen::MatrixXi nn = NearestNeighbours(X, k);

  // Reconstruction weights: minimise |x_i - sum_j w_ij x_j|^2 with sum w = 1.
  std::vector<Eigen::Triplet<double>> w_entries;
  w_entries.reserve(static_cast<std::size_t>(N) * k);
  Eigen::MatrixXd Z(X.rows(), k);
  for (Eigen::Index i = 0; i < N; ++i) {
    for (int n = 0; n < k; ++n) Z.col(n) = X.col(nn(n, i)) - X.col(i);
    Eigen::MatrixXd C = Z.transpose() * Z;
    const double trace = C.trace();
    C.diagonal().array() += o.regularisation * (trace > 0.0 ? trace : 1.0);
    Eigen::VectorXd w = C.ldlt().solve(Eigen::VectorXd::Ones(k));
    w /= w.sum();
    for (int n = 0; n < k; ++n) w_entries.emplace_back(static_cast<int>(i), nn(n, i), w[n]);
  }
  Eigen::SparseMatrix<double> W(N, N);
  W.setFromTriplets(w_entries.begin(), w_entries.end());
  Eigen::SparseMatrix<double> I(N, N);
  I.setIdentity();
  const Eigen::SparseMatrix<double> IW = I - W;
  const Eigen::SparseMatrix<double> M = Eigen::SparseMatrix<double>(IW.transpose()) * IW;

  // The d + 1 eigenvalues nearest a small negative shift: the bottom of M's
  // spectrum (M is positive semi-definite; its smallest, 0, is the constant vector).
  const int nev = d + 1;
  Spectra::SparseSymShiftSolve<double> op(M);
  // A kNN graph of a varied database has near-degenerate eigenvalues at the
  // bottom (loosely connected parts): a wider Krylov space on failure.
  Eigen::MatrixXd vectors;
  for (const int width : {40, 100, 200}) {
    const int ncv = static_cast<int>(std::min<Eigen::Index>(N, std::max(2 * nev + 1, width)));
    Spectra::SymEigsShiftSolver<Spectra::SparseSymShiftSolve<double>> eigs(op, nev, ncv, -1e-6);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 5000, 1e-9, Spectra::SortRule::SmallestAlge);
    if (eigs.info() == Spectra::CompInfo::Successful) {
      vectors = eigs.eigenvectors();  // N x nev, smallest eigenvalue first
      break;
    }
  }
  if (vectors.size() == 0) throw Error("LLE: the eigen solver did not converge (try other neighbours or dimensions)");
  Eigen::MatrixXd Y = vectors.rightCols(d).transpose();
  Standardise(Y);
  return Y;
}

Eigen::MatrixXd PcaEmbedding(const Eigen::MatrixXd& X, int dimensions) {
  if (dimensions < 1 || dimensions > X.rows() || X.cols() < 2) throw Error("PCA embedding: bad dimension count");
  const Eigen::VectorXd mean = X.rowwise().mean();
  const Eigen::MatrixXd centred = X.colwise() - mean;
  const Eigen::MatrixXd covariance = centred * centred.transpose() / static_cast<double>(X.cols() - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  const Eigen::MatrixXd basis = eig.eigenvectors().rightCols(dimensions).rowwise().reverse();  // largest first
  Eigen::MatrixXd Y = basis.transpose() * centred;
  Standardise(Y);
  return Y;
}

}  // namespace wavanim

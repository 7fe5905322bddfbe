// Solving with a sparse LDLT factor for a right-hand side of three columns (x, y, z) in one pass
// over the factor each way, as the non-rigid ICP does for every iteration.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCholesky>

namespace hyojo::registration {

// x = A^-1 B for an analysed and factorised Eigen::SimplicialLDLT `s` and a B of three columns.
// Eigen's own solve walks the factor once per column, and L (millions of entries for a face
// template) is far larger than the cache, so that costs three times the memory traffic. These
// are its operations in its order (P, L, D^-1, L^T, P^-1): the result is the same to the bit.
// Other column counts, or a factor Eigen left uncompressed, go to Eigen's solve.
template <class Ldlt>
Eigen::MatrixXd solve_rows(const Ldlt& s, const Eigen::MatrixXd& B) {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const auto& L = s.matrixL().nestedExpression();  // unit lower triangle, column-major, diagonal not stored
  if (B.cols() != 3 || !L.isCompressed()) return s.solve(B);
  const auto* outer = L.outerIndexPtr();
  const auto* inner = L.innerIndexPtr();
  const double* value = L.valuePtr();
  const Eigen::Index n = B.rows();
  const Eigen::VectorXd inverse_d = s.vectorD().cwiseInverse();
  Rows Y = B;
  if (s.permutationP().size() > 0) Y = s.permutationP() * B;
  for (Eigen::Index j = 0; j < n; ++j) {  // L y = P b
    const Eigen::RowVector3d yj = Y.row(j);
    if ((yj.array() == 0.0).all()) continue;  // exactly zero (Eigen skips those too)
    for (auto p = outer[j]; p < outer[j + 1]; ++p)
      if (inner[p] > j) Y.row(inner[p]) -= yj * value[p];
  }
  for (Eigen::Index j = 0; j < n; ++j) Y.row(j) = inverse_d[j] * Y.row(j);
  for (Eigen::Index j = n - 1; j >= 0; --j) {  // L^T x = D^-1 y
    Eigen::RowVector3d xj = Y.row(j);
    for (auto p = outer[j]; p < outer[j + 1]; ++p)
      if (inner[p] > j) xj -= value[p] * Y.row(inner[p]);
    Y.row(j) = xj;
  }
  if (s.permutationP().size() > 0) return s.permutationPinv() * Y;
  return Y;
}

}  // namespace hyojo::registration

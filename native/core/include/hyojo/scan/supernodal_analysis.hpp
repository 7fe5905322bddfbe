// The symbolic half of a supernodal sparse Cholesky factorisation: which columns of the factor L
// share a row pattern (supernodes), which rows each has, and where every entry of the matrix lands
// in the factor's dense blocks. It depends only on the matrix's pattern and ordering, so one
// analysis serves every factorisation of the non-rigid ICP (each stage and each scan of a template).
#pragma once
#include <Eigen/Sparse>
#include <cstdint>
#include <vector>

namespace hyojo::registration {

// The factor of P A P^T is stored supernode by supernode: supernode s owns the columns
// [first_column[s], first_column[s + 1]) and the rows rows[row_start[s] .. row_start[s + 1]) (its
// own columns first, then the rows below, ascending), as one dense column-major block of
// rows x columns doubles starting at value_start[s].
struct SupernodalAnalysis {
  Eigen::Index size = 0;
  std::vector<int> order;     // order[k]: the unknown of A placed k-th (a postorder of the given ordering)
  std::vector<int> first_column;
  std::vector<int64_t> row_start;
  std::vector<int> rows;
  std::vector<int64_t> value_start;
  std::vector<int> supernode_of;  // the supernode owning each column of the factor
  // The pattern analysed (A's outer and inner indices) and, for each stored entry of A, its place
  // among the factor's values (-1 above the diagonal: only the lower triangle is read).
  std::vector<int> pattern_outer, pattern_inner;
  std::vector<int64_t> entry_slot;
  // The stored entries of A's lower triangle by the supernode they land in: supernode s's are
  // entries[entry_start[s] .. entry_start[s + 1]), so a factorisation fills each block just
  // before it works on it, while it is in cache.
  std::vector<int> entries;
  std::vector<int64_t> entry_start;

  int supernodes() const { return static_cast<int>(first_column.size()) - 1; }
  int64_t factor_values() const { return value_start.back(); }
  // Whether A has exactly the pattern analysed (so its values can be factorised with it).
  bool has_pattern_of(const Eigen::SparseMatrix<double>& A) const;
};

// Analyses the lower triangle of the compressed square matrix A in the given fill-reducing order
// (order[k]: the unknown placed k-th; empty: the natural order). Neighbouring columns whose
// patterns nearly agree are merged into one supernode (relaxed amalgamation): a few explicit zeros
// buy larger dense blocks. Throws hyojo::Error on a non-square matrix or an order that is not a
// permutation.
SupernodalAnalysis analyse_supernodal(const Eigen::SparseMatrix<double>& A, const std::vector<int>& order);

}  // namespace hyojo::registration

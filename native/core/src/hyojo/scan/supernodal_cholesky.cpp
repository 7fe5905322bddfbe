// Left-looking supernodal Cholesky: numeric factorisation and solve (see the header).
// Its dense products and triangular solves go to OpenBLAS (the project builds Eigen with
// EIGEN_USE_BLAS), held at one thread while an ICP runs (single_threaded_blas.hpp).
#include "hyojo/scan/supernodal_cholesky.hpp"

#include <Eigen/Cholesky>
#include <string>

#include "hyojo/error.hpp"

namespace hyojo::registration {
namespace {

using Block = Eigen::Map<Eigen::MatrixXd>;
using ConstBlock = Eigen::Map<const Eigen::MatrixXd>;

struct Supernode {
  int first, columns;
  int64_t row_begin, rows;
};

Supernode supernode(const SupernodalAnalysis& a, int s) {
  return {a.first_column[s], a.first_column[s + 1] - a.first_column[s], a.row_start[s],
          a.row_start[s + 1] - a.row_start[s]};
}

// The factor memory freed last on this thread, kept for its next factorisation.
std::vector<double>& spare_values() {
  thread_local std::vector<double> spare;
  return spare;
}

}  // namespace

SupernodalCholesky::~SupernodalCholesky() {
  std::vector<double>& spare = spare_values();
  if (values_.capacity() > spare.capacity()) spare.swap(values_);
}

void SupernodalCholesky::analyse(const Eigen::SparseMatrix<double>& A, const std::vector<int>& order) {
  analysis_ = std::make_shared<const SupernodalAnalysis>(analyse_supernodal(A, order));
  factorised_ = false;
}

// For each supernode s in order: its columns of A, minus the updates of every earlier supernode d
// with rows in s's columns (L_d's rows from there down times L_d's rows inside s, transposed), then
// a dense Cholesky of the diagonal block and a triangular solve of the block below it. Each
// supernode d waits in the list of the next supernode it updates, with the row it has reached.
void SupernodalCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  factorised_ = false;
  if (!analysis_) throw Error("sparse Cholesky: factorised before its pattern was analysed");
  const SupernodalAnalysis& a = *analysis_;
  if (!a.has_pattern_of(A)) throw Error("sparse Cholesky: the matrix's pattern is not the one analysed");
  // Each block is zeroed and given A's entries when its turn comes (below), not in a pass over
  // the whole factor first: a second trip through memory the size of the factor.
  const size_t count = static_cast<size_t>(a.factor_values());
  if (values_.capacity() < count && spare_values().capacity() >= count) values_.swap(spare_values());
  values_.resize(count);
  const double* entries = A.valuePtr();

  const int supernodes = a.supernodes();
  std::vector<int> waiting(supernodes, -1), next_waiting(supernodes, -1), local(a.size, 0);
  std::vector<int64_t> reached(supernodes, 0);
  std::vector<int> relative;
  Eigen::MatrixXd update;
  auto wait_for = [&](int d, int64_t row) {  // queue d for the supernode owning its row-th row
    const Supernode sd = supernode(a, d);
    reached[d] = row;
    if (row >= sd.rows) return;
    const int t = a.supernode_of[a.rows[sd.row_begin + row]];
    next_waiting[d] = waiting[t];
    waiting[t] = d;
  };
  for (int s = 0; s < supernodes; ++s) {
    const Supernode ss = supernode(a, s);
    const int last = ss.first + ss.columns;
    Block Ls(values_.data() + a.value_start[s], ss.rows, ss.columns);
    Ls.setZero();
    for (int64_t q = a.entry_start[s]; q < a.entry_start[s + 1]; ++q)
      values_[a.entry_slot[a.entries[q]]] = entries[a.entries[q]];
    for (int64_t r = 0; r < ss.rows; ++r) local[a.rows[ss.row_begin + r]] = static_cast<int>(r);
    for (int d = waiting[s]; d != -1;) {
      const int after = next_waiting[d];
      const Supernode sd = supernode(a, d);
      const int* drows = a.rows.data() + sd.row_begin;
      const int64_t p1 = reached[d];
      int64_t p2 = p1;
      while (p2 < sd.rows && drows[p2] < last) ++p2;
      const ConstBlock Ld(values_.data() + a.value_start[d], sd.rows, sd.columns);
      const Eigen::Index below = sd.rows - p1, inside = p2 - p1;
      update.resize(below, inside);
      update.noalias() = Ld.middleRows(p1, below) * Ld.middleRows(p1, inside).transpose();
      relative.resize(below);
      for (Eigen::Index r = 0; r < below; ++r) relative[r] = local[drows[p1 + r]];
      for (Eigen::Index c = 0; c < inside; ++c) {
        double* target = Ls.col(drows[p1 + c] - ss.first).data();
        const double* u = update.col(c).data();
        for (Eigen::Index r = c; r < below; ++r) target[relative[r]] -= u[r];
      }
      wait_for(d, p2);
      d = after;
    }
    auto diagonal = Ls.topRows(ss.columns);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(diagonal);
    if (llt.info() != Eigen::Success)
      throw Error("sparse Cholesky: the matrix is not positive definite (at unknown " +
                  std::to_string(a.order[ss.first]) + " of " + std::to_string(a.size) + ")");
    if (ss.rows > ss.columns)
      diagonal.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(
          Ls.bottomRows(ss.rows - ss.columns));
    wait_for(s, ss.columns);
  }
  factorised_ = true;
}

namespace {

// L y = P b column by column within each supernode (each column's entries pushed to the rows they
// belong to), L^T z = y backwards (each column gathering them), x = P^T z: the simplicial solve's
// arithmetic over dense columns. The solve is bound by reading L, so plain loops, with the
// right-hand side kept by rows (a row's columns side by side) and the ICP's three columns fixed
// at compile time, beat dense kernels on blocks this small.
template <int Columns>
Eigen::MatrixXd solve_by_rows(const SupernodalAnalysis& a, const std::vector<double>& values, const Eigen::MatrixXd& B) {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Columns, Eigen::RowMajor>;
  using Row = Eigen::Matrix<double, 1, Columns>;
  const Eigen::Index n = a.size, k = B.cols();
  Rows Y(n, k);
  for (Eigen::Index i = 0; i < n; ++i) Y.row(i) = B.row(a.order[i]);
  const int supernodes = a.supernodes();
  for (int s = 0; s < supernodes; ++s) {
    const Supernode ss = supernode(a, s);
    const int* rows = a.rows.data() + ss.row_begin;
    for (int c = 0; c < ss.columns; ++c) {
      const double* column = values.data() + a.value_start[s] + static_cast<int64_t>(c) * ss.rows;
      const Row y = Y.row(ss.first + c) / column[c];
      Y.row(ss.first + c) = y;
      for (int64_t r = c + 1; r < ss.rows; ++r) Y.row(rows[r]) -= column[r] * y;
    }
  }
  for (int s = supernodes - 1; s >= 0; --s) {
    const Supernode ss = supernode(a, s);
    const int* rows = a.rows.data() + ss.row_begin;
    for (int c = ss.columns - 1; c >= 0; --c) {
      const double* column = values.data() + a.value_start[s] + static_cast<int64_t>(c) * ss.rows;
      Row z = Y.row(ss.first + c);
      for (int64_t r = c + 1; r < ss.rows; ++r) z -= column[r] * Y.row(rows[r]);
      Y.row(ss.first + c) = z / column[c];
    }
  }
  Eigen::MatrixXd X(n, k);
  for (Eigen::Index i = 0; i < n; ++i) X.row(a.order[i]) = Y.row(i);
  return X;
}

}  // namespace

Eigen::MatrixXd SupernodalCholesky::solve(const Eigen::MatrixXd& B) const {
  if (!factorised_) throw Error("sparse Cholesky: solved before a successful factorisation");
  const SupernodalAnalysis& a = *analysis_;
  if (B.rows() != a.size)
    throw Error("sparse Cholesky: the right-hand side has " + std::to_string(B.rows()) + " rows, the matrix " +
                std::to_string(a.size));
  if (B.cols() == 3) return solve_by_rows<3>(a, values_, B);
  return solve_by_rows<Eigen::Dynamic>(a, values_, B);
}

}  // namespace hyojo::registration

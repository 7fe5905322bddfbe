// Symbolic analysis of a supernodal Cholesky factorisation (see the header).
#include "hyojo/scan/supernodal_analysis.hpp"

#include <algorithm>
#include <string>

#include "hyojo/error.hpp"

namespace hyojo::registration {
namespace {

// The lower triangle of P A P^T by rows: for row i, the columns j < i with an entry, and for
// every entry of A (lower triangle, diagonal included) its permuted row and column.
struct PermutedPattern {
  std::vector<int> row_ptr, row_cols;       // strictly below the diagonal, by row
  std::vector<int> col_ptr, col_rows;       // lower triangle with the diagonal, by column
  std::vector<int64_t> col_entry;           // the index of that entry among A's stored values
};

PermutedPattern permuted_pattern(const Eigen::SparseMatrix<double>& A, const std::vector<int>& position) {
  const int n = static_cast<int>(A.cols());
  PermutedPattern p;
  p.row_ptr.assign(n + 1, 0);
  p.col_ptr.assign(n + 1, 0);
  auto for_each_lower = [&](auto&& visit) {
    for (int c = 0; c < n; ++c)
      for (auto k = A.outerIndexPtr()[c]; k < A.outerIndexPtr()[c + 1]; ++k) {
        const int r = A.innerIndexPtr()[k];
        if (r < c) continue;
        const int i = position[r], j = position[c];
        visit(std::max(i, j), std::min(i, j), static_cast<int64_t>(k));
      }
  };
  for_each_lower([&](int i, int j, int64_t) {
    if (i != j) ++p.row_ptr[i + 1];
    ++p.col_ptr[j + 1];
  });
  for (int i = 0; i < n; ++i) {
    p.row_ptr[i + 1] += p.row_ptr[i];
    p.col_ptr[i + 1] += p.col_ptr[i];
  }
  p.row_cols.resize(p.row_ptr[n]);
  p.col_rows.resize(p.col_ptr[n]);
  p.col_entry.resize(p.col_ptr[n]);
  std::vector<int> row_fill(p.row_ptr.begin(), p.row_ptr.end() - 1), col_fill(p.col_ptr.begin(), p.col_ptr.end() - 1);
  for_each_lower([&](int i, int j, int64_t k) {
    if (i != j) p.row_cols[row_fill[i]++] = j;
    p.col_rows[col_fill[j]] = i;
    p.col_entry[col_fill[j]++] = k;
  });
  return p;
}

// The elimination tree (Liu's algorithm with path compression): parent[j] is the first row below
// j in column j of L, -1 for a root.
std::vector<int> elimination_tree(const PermutedPattern& p, int n) {
  std::vector<int> parent(n, -1), ancestor(n, -1);
  for (int k = 0; k < n; ++k)
    for (int q = p.row_ptr[k]; q < p.row_ptr[k + 1]; ++q)
      for (int i = p.row_cols[q]; i != -1 && i < k;) {
        const int next = ancestor[i];
        ancestor[i] = k;
        if (next == -1) parent[i] = k;
        i = next;
      }
  return parent;
}

// The nodes of the tree in postorder (children in ascending order, so the result is one order).
std::vector<int> postorder(const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> head(n, -1), next(n, -1), post, stack;
  for (int j = n - 1; j >= 0; --j)
    if (parent[j] != -1) {
      next[j] = head[parent[j]];
      head[parent[j]] = j;
    }
  post.reserve(n);
  for (int root = 0; root < n; ++root) {
    if (parent[root] != -1) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const int j = stack.back();
      if (head[j] != -1) {  // descend into the next child, leaving j on the stack
        const int child = head[j];
        head[j] = next[child];
        stack.push_back(child);
      } else {
        stack.pop_back();
        post.push_back(j);
      }
    }
  }
  return post;
}

// The number of entries of each column of L (diagonal included): row i of L holds the nodes on the
// tree paths from the columns of row i of A up to i, each visited once.
std::vector<int> column_counts(const PermutedPattern& p, const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> count(n, 1), mark(n, -1);
  for (int k = 0; k < n; ++k) {
    mark[k] = k;
    for (int q = p.row_ptr[k]; q < p.row_ptr[k + 1]; ++q)
      for (int i = p.row_cols[q]; mark[i] != k; i = parent[i]) {
        ++count[i];
        mark[i] = k;
      }
  }
  return count;
}

// Entries of a lower-trapezoidal block of `rows` rows and `cols` columns.
int64_t trapezoid(int64_t rows, int64_t cols) { return cols * rows - cols * (cols - 1) / 2; }

// CHOLMOD's default relaxation: a supernode of at most 4 columns always absorbs its child, larger
// ones while the explicit zeros stay under a share that falls with the size (larger dense blocks
// run faster, but zeros cost arithmetic and memory).
bool worth_merging(int64_t columns, double zero_share) {
  if (columns <= 4) return true;
  if (columns <= 16) return zero_share < 0.8;
  if (columns <= 48) return zero_share < 0.1;
  return zero_share < 0.05;
}

// Supernodes as the first column of each: fundamental ones (a chain of columns whose patterns
// nest exactly), then each merged with its parent when that pays (relaxed amalgamation).
std::vector<int> supernode_columns(const std::vector<int>& parent, const std::vector<int>& count) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> first;
  for (int j = 0; j < n; ++j)
    if (j == 0 || parent[j - 1] != j || count[j - 1] != count[j] + 1) first.push_back(j);
  first.push_back(n);
  const int fundamental = static_cast<int>(first.size()) - 1;
  // Backwards, so a supernode's parent (the next one, when it is its parent) is already merged
  // with its own parents: `end[s]` is the last fundamental supernode of the group s starts.
  std::vector<int> end(fundamental);
  std::vector<int64_t> cols(fundamental), rows(fundamental), zeros(fundamental, 0);
  for (int s = fundamental - 1; s >= 0; --s) {
    cols[s] = first[s + 1] - first[s];
    rows[s] = count[first[s]];
    end[s] = s;
    if (s + 1 >= fundamental || parent[first[s + 1] - 1] != first[s + 1]) continue;
    const int g = s + 1;  // the group of the parent, begun at s + 1
    const int64_t merged_cols = cols[s] + cols[g], merged_rows = cols[s] + rows[g];
    const int64_t merged = trapezoid(merged_rows, merged_cols);
    const int64_t new_zeros = merged - (trapezoid(rows[s], cols[s]) - zeros[s]) - (trapezoid(rows[g], cols[g]) - zeros[g]);
    if (!worth_merging(merged_cols, static_cast<double>(new_zeros) / static_cast<double>(merged))) continue;
    cols[s] = merged_cols;
    rows[s] = merged_rows;
    zeros[s] = new_zeros;
    end[s] = end[g];
  }
  std::vector<int> merged_first;
  for (int s = 0; s < fundamental; s = end[s] + 1) merged_first.push_back(first[s]);
  merged_first.push_back(n);
  return merged_first;
}

std::vector<int> checked_order(const std::vector<int>& order, int n) {
  if (order.empty()) {
    std::vector<int> natural(n);
    for (int k = 0; k < n; ++k) natural[k] = k;
    return natural;
  }
  std::vector<char> seen(n, 0);
  bool ok = static_cast<int>(order.size()) == n;
  for (size_t k = 0; ok && k < order.size(); ++k) {
    ok = order[k] >= 0 && order[k] < n && !seen[order[k]];
    if (ok) seen[order[k]] = 1;
  }
  if (!ok)
    throw Error("sparse Cholesky: the ordering is not a permutation of the " + std::to_string(n) + " unknowns");
  return order;
}

std::vector<int> inverse(const std::vector<int>& order) {
  std::vector<int> position(order.size());
  for (size_t k = 0; k < order.size(); ++k) position[order[k]] = static_cast<int>(k);
  return position;
}

}  // namespace

bool SupernodalAnalysis::has_pattern_of(const Eigen::SparseMatrix<double>& A) const {
  if (A.rows() != size || A.cols() != size || !A.isCompressed() || A.nonZeros() != static_cast<Eigen::Index>(pattern_inner.size()))
    return false;
  return std::equal(pattern_outer.begin(), pattern_outer.end(), A.outerIndexPtr()) &&
         std::equal(pattern_inner.begin(), pattern_inner.end(), A.innerIndexPtr());
}

SupernodalAnalysis analyse_supernodal(const Eigen::SparseMatrix<double>& A_in, const std::vector<int>& given_order) {
  if (A_in.rows() != A_in.cols())
    throw Error("sparse Cholesky: the matrix must be square (it is " + std::to_string(A_in.rows()) + " x " +
                std::to_string(A_in.cols()) + ")");
  Eigen::SparseMatrix<double> compressed;
  const Eigen::SparseMatrix<double>* A = &A_in;
  if (!A_in.isCompressed()) {
    compressed = A_in;
    compressed.makeCompressed();
    A = &compressed;
  }
  const int n = static_cast<int>(A->cols());
  SupernodalAnalysis a;
  a.size = n;
  // The given order, postordered along its elimination tree: the same fill, and every supernode's
  // columns (and every subtree's) become consecutive.
  const std::vector<int> order = checked_order(given_order, n);
  const std::vector<int> post = postorder(elimination_tree(permuted_pattern(*A, inverse(order)), n));
  a.order.resize(n);
  for (int k = 0; k < n; ++k) a.order[k] = order[post[k]];
  const PermutedPattern p = permuted_pattern(*A, inverse(a.order));
  const std::vector<int> parent = elimination_tree(p, n);
  a.first_column = supernode_columns(parent, column_counts(p, parent));

  const int supernodes = a.supernodes();
  a.supernode_of.resize(n);
  for (int s = 0; s < supernodes; ++s)
    std::fill(a.supernode_of.begin() + a.first_column[s], a.supernode_of.begin() + a.first_column[s + 1], s);
  // Each supernode's rows: its columns, A's entries below them, and its children's rows below them
  // (children come first in postorder, so theirs are known).
  a.row_start.assign(1, 0);
  a.value_start.assign(1, 0);
  a.entry_slot.assign(static_cast<size_t>(A->nonZeros()), -1);
  a.entry_start.assign(1, 0);
  a.entries.clear();
  std::vector<std::vector<int>> children(supernodes);
  std::vector<int> mark(n, -1), local(n, 0);
  for (int s = 0; s < supernodes; ++s) {
    const int f = a.first_column[s], l = a.first_column[s + 1];
    const size_t begin = a.rows.size();
    for (int j = f; j < l; ++j) {
      a.rows.push_back(j);
      mark[j] = s;
    }
    auto add = [&](int i) {
      if (i >= l && mark[i] != s) {
        mark[i] = s;
        a.rows.push_back(i);
      }
    };
    for (int j = f; j < l; ++j)
      for (int q = p.col_ptr[j]; q < p.col_ptr[j + 1]; ++q) add(p.col_rows[q]);
    for (const int c : children[s])
      for (int64_t q = a.row_start[c]; q < a.row_start[c + 1]; ++q) add(a.rows[q]);
    std::sort(a.rows.begin() + begin + (l - f), a.rows.end());
    const int64_t m = static_cast<int64_t>(a.rows.size() - begin);
    a.row_start.push_back(static_cast<int64_t>(a.rows.size()));
    a.value_start.push_back(a.value_start.back() + m * (l - f));
    if (m > l - f) children[a.supernode_of[a.rows[begin + (l - f)]]].push_back(s);
    for (int64_t r = 0; r < m; ++r) local[a.rows[begin + r]] = static_cast<int>(r);
    for (int j = f; j < l; ++j)
      for (int q = p.col_ptr[j]; q < p.col_ptr[j + 1]; ++q) {
        a.entry_slot[p.col_entry[q]] = a.value_start[s] + static_cast<int64_t>(j - f) * m + local[p.col_rows[q]];
        a.entries.push_back(p.col_entry[q]);
      }
    a.entry_start.push_back(static_cast<int64_t>(a.entries.size()));
  }
  a.pattern_outer.assign(A->outerIndexPtr(), A->outerIndexPtr() + n + 1);
  a.pattern_inner.assign(A->innerIndexPtr(), A->innerIndexPtr() + A->nonZeros());
  return a;
}

}  // namespace hyojo::registration

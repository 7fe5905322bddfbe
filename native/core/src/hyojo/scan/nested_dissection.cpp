// METIS nested dissection on the graph of blocks (see the header).
#include "hyojo/scan/nested_dissection.hpp"

#include <metis.h>

#include <algorithm>
#include <mutex>
#include <numeric>
#include <string>

#include "hyojo/error.hpp"

namespace hyojo::registration {
namespace {

// METIS draws its random matchings from one generator in global variables (GKlib's), reseeded at
// every call: two orderings at the same time interleave it and come out different, and so would
// two scans registered at the same time. One ordering at a time; it is a small part of a solve.
std::mutex& metis_lock() {
  static std::mutex lock;
  return lock;
}

}  // namespace

std::vector<int> block_nested_dissection(const Eigen::SparseMatrix<double>& A, int block) {
  if (block < 1 || A.rows() != A.cols() || A.cols() % block != 0)
    throw Error("nested dissection: the matrix must be square with a size that is a multiple of " +
                std::to_string(block) + " (it is " + std::to_string(A.rows()) + " x " + std::to_string(A.cols()) + ")");
  const idx_t nodes = static_cast<idx_t>(A.cols() / block);
  std::vector<int> order(static_cast<size_t>(A.cols()));
  std::iota(order.begin(), order.end(), 0);
  if (nodes < 3) return order;  // nothing to dissect (and METIS wants a graph)

  // The block graph in METIS's compressed form: symmetric, no self loops, each edge once per side.
  std::vector<std::vector<idx_t>> neighbours(static_cast<size_t>(nodes));
  for (Eigen::Index c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it) {
      const idx_t i = static_cast<idx_t>(it.row() / block), j = static_cast<idx_t>(c / block);
      if (i == j) continue;
      neighbours[i].push_back(j);
      neighbours[j].push_back(i);
    }
  std::vector<idx_t> xadj(static_cast<size_t>(nodes) + 1, 0), adjncy;
  for (idx_t i = 0; i < nodes; ++i) {
    auto& nb = neighbours[i];
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    adjncy.insert(adjncy.end(), nb.begin(), nb.end());
    xadj[i + 1] = static_cast<idx_t>(adjncy.size());
  }
  if (adjncy.empty()) return order;  // a block diagonal matrix has no fill in any order

  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);  // METIS's fixed default seed: the same order every run
  idx_t n = nodes;
  std::vector<idx_t> perm(static_cast<size_t>(nodes)), iperm(static_cast<size_t>(nodes));
  int status;
  {
    const std::lock_guard<std::mutex> guard(metis_lock());
    status = METIS_NodeND(&n, xadj.data(), adjncy.data(), nullptr, options, perm.data(), iperm.data());
  }
  if (status != METIS_OK)
    throw Error("nested dissection: METIS could not order the " + std::to_string(nodes) + "-block graph");
  for (idx_t k = 0; k < nodes; ++k)  // perm[k]: the block placed k-th
    for (int b = 0; b < block; ++b) order[static_cast<size_t>(block * k + b)] = static_cast<int>(block * perm[k] + b);
  return order;
}

}  // namespace hyojo::registration

// A fill-reducing ordering for sparse symmetric systems whose unknowns come in blocks, such as the
// non-rigid ICP's normal equations (one 4x4 affine block per template vertex): METIS nested
// dissection of the graph of blocks, each block's unknowns kept together. On the 13,294-vertex
// ICT template it halves the factorisation's time against Eigen's AMD on the scalar unknowns.
#pragma once
#include <Eigen/Sparse>
#include <vector>

namespace hyojo::registration {

// The new order of A's unknowns: order[k] is the unknown placed k-th. A is square with a size that
// is a multiple of `block`; either triangle or both may be stored. Throws hyojo::Error otherwise.
std::vector<int> block_nested_dissection(const Eigen::SparseMatrix<double>& A, int block);

// The same as an Eigen ordering, e.g. Eigen::SimplicialLDLT<SpMat, Eigen::Lower, BlockNestedDissection<4>>.
template <int Block>
struct BlockNestedDissection {
  template <typename MatrixType, typename StorageIndex>
  void operator()(const MatrixType& A, Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, StorageIndex>& perm) {
    const std::vector<int> order = block_nested_dissection(Eigen::SparseMatrix<double>(A), Block);
    perm.resize(static_cast<Eigen::Index>(order.size()));
    for (size_t k = 0; k < order.size(); ++k) perm.indices()[static_cast<Eigen::Index>(k)] = order[k];
  }
};

}  // namespace hyojo::registration

// A supernodal sparse Cholesky factorisation A = P^T L L^T P for symmetric positive definite
// systems such as the non-rigid ICP's normal equations. Where a simplicial factorisation (Eigen's
// SimplicialLDLT) does its arithmetic one scalar at a time through index arrays, this one does the
// same arithmetic on dense blocks of columns that share their rows (dense Cholesky, triangular
// solves and matrix products), several times faster on a face template's system.
#pragma once
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <memory>
#include <vector>

#include "hyojo/scan/supernodal_analysis.hpp"

namespace hyojo::registration {

class SupernodalCholesky {
 public:
  SupernodalCholesky() = default;
  SupernodalCholesky(SupernodalCholesky&&) = default;
  SupernodalCholesky& operator=(SupernodalCholesky&&) = default;
  // Hands its factor's memory to the thread's next factorisation (see values_).
  ~SupernodalCholesky();

  // Analyses A's pattern (its lower triangle) in the given fill-reducing order (see
  // analyse_supernodal); the analysis can be shared with other factorisations of the same pattern.
  void analyse(const Eigen::SparseMatrix<double>& A, const std::vector<int>& order);
  void use_analysis(std::shared_ptr<const SupernodalAnalysis> analysis) {
    analysis_ = std::move(analysis);
    factorised_ = false;
  }
  const std::shared_ptr<const SupernodalAnalysis>& analysis() const { return analysis_; }

  // Factorises A's values (its lower triangle; the pattern analysed). Throws hyojo::Error when the
  // pattern is not the one analysed or A is not positive definite. The arithmetic runs in one
  // order whatever the thread count, so the factor is the same to the bit.
  void factorize(const Eigen::SparseMatrix<double>& A);
  // x = A^-1 B for any number of columns (the ICP's three, x, y and z, in one pass over L).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

 private:
  std::shared_ptr<const SupernodalAnalysis> analysis_;
  // The supernodes' dense blocks (see SupernodalAnalysis). Tens of megabytes for a face template:
  // a fresh allocation of that size comes from the system untouched, and its first touch page by
  // page cost a scan as much as two factorisations, so a thread keeps the last one freed for its
  // next factorisation (a database's next scan).
  std::vector<double> values_;
  bool factorised_ = false;
};

}  // namespace hyojo::registration

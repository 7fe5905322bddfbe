// The three-column LDLT solve of the non-rigid ICP: the same bits as Eigen's column-by-column solve.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>

#include "hyojo/scan/ldlt_rows.hpp"
#include "hyojo/scan/nested_dissection.hpp"
#include "scan/nicp_like_matrix.hpp"

using namespace hyojo::registration;

namespace {

Eigen::MatrixXd random_columns(Eigen::Index rows, Eigen::Index cols) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(rows, cols);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = g(rng);
  B.row(5).setZero();  // a row of exact zeros takes the skip path
  return B;
}

// Bit for bit, not within a tolerance: the registration's results must not move at all.
template <class Ldlt>
void expect_same_bits_as_eigen(const SpMat& A) {
  const Ldlt s(A);
  ASSERT_EQ(s.info(), Eigen::Success);
  const Eigen::MatrixXd B = random_columns(A.rows(), 3);
  const Eigen::MatrixXd ours = solve_rows(s, B), eigens = s.solve(B);
  EXPECT_TRUE((ours.array() == eigens.array()).all()) << "max difference " << (ours - eigens).cwiseAbs().maxCoeff();
  // and it is a solve: the residual is at rounding level
  EXPECT_LT((SpMat(A.selfadjointView<Eigen::Lower>()) * ours - B).norm(), 1e-8 * B.norm());
}

}  // namespace

TEST(LdltRows, MatchesEigensSolveWithNestedDissection) {
  expect_same_bits_as_eigen<Eigen::SimplicialLDLT<SpMat, Eigen::Lower, BlockNestedDissection<4>>>(nicp_like_matrix(40));
}

TEST(LdltRows, MatchesEigensSolveWithAmdAndWithoutAnOrdering) {
  const SpMat A = nicp_like_matrix(25);
  expect_same_bits_as_eigen<Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>>>(A);
  expect_same_bits_as_eigen<Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::NaturalOrdering<int>>>(A);
}

TEST(LdltRows, OtherColumnCountsAreEigensSolve) {
  const SpMat A = nicp_like_matrix(10);
  const Eigen::SimplicialLDLT<SpMat> s(A);
  const Eigen::MatrixXd B = random_columns(A.rows(), 2);
  EXPECT_TRUE((solve_rows(s, B).array() == s.solve(B).array()).all());
}

// The supernodal Cholesky against Eigen's SimplicialLDLT: the same solutions to rounding level on
// random block-sparse SPD matrices and on the non-rigid ICP's system of a synthetic surface.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>
#include <set>

#include "hyojo/error.hpp"
#include "hyojo/scan/nested_dissection.hpp"
#include "hyojo/scan/supernodal_cholesky.hpp"
#include "scan/nicp_like_matrix.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;

namespace {

Eigen::MatrixXd random_columns(Eigen::Index rows, Eigen::Index cols, unsigned seed = 11) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(rows, cols);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = g(rng);
  return B;
}

// A random SPD matrix of `blocks` dense b x b blocks, each coupled to a few random others (none when
// `links` is 0: a disconnected, block diagonal pattern). Lower triangle; diagonally dominant.
SpMat random_block_spd(int blocks, int b, int links, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, blocks - 1);
  std::set<std::pair<int, int>> edges;
  for (int i = 0; i < blocks; ++i)
    for (int e = 0; e < links; ++e) {
      const int j = pick(rng);
      if (j != i) edges.insert({std::max(i, j), std::min(i, j)});
    }
  std::vector<Eigen::Triplet<double>> trips;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(blocks * b, 1.0);
  for (const auto& [i, j] : edges)
    for (int r = 0; r < b; ++r)
      for (int c = 0; c < b; ++c) {
        const double v = u(rng);
        trips.emplace_back(b * i + r, b * j + c, v);
        diagonal[b * i + r] += std::abs(v);
        diagonal[b * j + c] += std::abs(v);
      }
  for (int i = 0; i < blocks; ++i)
    for (int c = 0; c < b; ++c) {
      for (int r = c + 1; r < b; ++r) {
        const double v = 0.5 * u(rng);
        trips.emplace_back(b * i + r, b * i + c, v);
        diagonal[b * i + r] += std::abs(v);
        diagonal[b * i + c] += std::abs(v);
      }
    }
  for (int k = 0; k < blocks * b; ++k) trips.emplace_back(k, k, diagonal[k]);
  SpMat A(blocks * b, blocks * b);
  A.setFromTriplets(trips.begin(), trips.end());
  return A;
}

double relative_difference(const Eigen::MatrixXd& x, const Eigen::MatrixXd& reference) {
  return (x - reference).norm() / reference.norm();
}

// Our solution against Eigen's SimplicialLDLT (the solver the ICP used before) and the residual.
void expect_solves_like_eigen(const SpMat& A, const std::vector<int>& order, Eigen::Index columns = 3) {
  SupernodalCholesky ours;
  ours.analyse(A, order);
  ours.factorize(A);
  const Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> eigens(A);
  ASSERT_EQ(eigens.info(), Eigen::Success);
  const Eigen::MatrixXd B = random_columns(A.rows(), columns);
  const Eigen::MatrixXd x = ours.solve(B);
  EXPECT_LT(relative_difference(x, eigens.solve(B)), 1e-10);
  EXPECT_LT((SpMat(A.selfadjointView<Eigen::Lower>()) * x - B).norm(), 1e-10 * B.norm());
}

}  // namespace

TEST(SupernodalCholesky, SolvesRandomBlockSparseMatricesLikeEigen) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const SpMat A = random_block_spd(120, 4, 3, seed);
    expect_solves_like_eigen(A, {});                             // natural order: much fill, large supernodes
    expect_solves_like_eigen(A, block_nested_dissection(A, 4));  // the ICP's order
  }
  expect_solves_like_eigen(random_block_spd(50, 3, 2, 9), {}, 1);  // one column, blocks of 3
  expect_solves_like_eigen(random_block_spd(50, 1, 2, 9), {}, 5);  // scalar unknowns, five columns
}

TEST(SupernodalCholesky, OneByOneAndDisconnectedPatterns) {
  SpMat one(1, 1);
  one.insert(0, 0) = 4.0;
  one.makeCompressed();
  SupernodalCholesky s;
  s.analyse(one, {});
  s.factorize(one);
  const Eigen::MatrixXd x = s.solve(Eigen::MatrixXd::Constant(1, 3, 2.0));
  EXPECT_DOUBLE_EQ(x(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(x(0, 2), 0.5);
  const SpMat blockdiag = random_block_spd(40, 4, 0, 5);
  expect_solves_like_eigen(blockdiag, {});
  expect_solves_like_eigen(blockdiag, block_nested_dissection(blockdiag, 4));
  expect_solves_like_eigen(random_block_spd(40, 1, 0, 5), {});  // diagonal
}

TEST(SupernodalCholesky, SolvesTheIcpSystemOfASurfaceLikeEigen) {
  const Mesh surface = test_data::ellipsoid(30, 60);
  for (const double stiffness : {50.0, 2.0, 0.5}) {
    const SpMat A = nicp_system(surface, stiffness);
    expect_solves_like_eigen(A, block_nested_dissection(A, 4));
  }
  expect_solves_like_eigen(nicp_like_matrix(30), block_nested_dissection(nicp_like_matrix(30), 4));
}

TEST(SupernodalCholesky, RefactorisesNewValuesOnTheSameAnalysis) {
  const Mesh surface = test_data::ellipsoid(20, 40);
  const SpMat stiff = nicp_system(surface, 50.0), soft = nicp_system(surface, 1.0);
  SupernodalCholesky s;
  s.analyse(stiff, block_nested_dissection(stiff, 4));
  const auto analysis = s.analysis();
  s.factorize(stiff);
  s.factorize(soft);
  EXPECT_EQ(s.analysis(), analysis);  // not analysed again
  const Eigen::MatrixXd B = random_columns(soft.rows(), 3);
  const Eigen::SimplicialLDLT<SpMat> eigens(soft);
  EXPECT_LT(relative_difference(s.solve(B), eigens.solve(B)), 1e-10);
  // another factorisation sharing the analysis gives the same bits
  SupernodalCholesky shared;
  shared.use_analysis(analysis);
  shared.factorize(soft);
  EXPECT_TRUE((shared.solve(B).array() == s.solve(B).array()).all());
}

TEST(SupernodalCholesky, EachRightHandSideIsSolvedAlone) {
  // The solve takes all right-hand sides through the factor together; each column still sees only
  // its own arithmetic: three columns together (the ICP's x, y, z) give each column's one-column
  // solution bit for bit, and all agree with Eigen's simplicial solve to 1e-12.
  const Mesh surface = test_data::ellipsoid(24, 48);
  const SpMat A = nicp_system(surface, 2.0);
  SupernodalCholesky s;
  s.analyse(A, block_nested_dissection(A, 4));
  s.factorize(A);
  const Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> eigens(A);
  const Eigen::MatrixXd B = random_columns(A.rows(), 5, 3);
  const Eigen::MatrixXd together = s.solve(B.leftCols(3)), five = s.solve(B);
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    const Eigen::MatrixXd alone = s.solve(B.col(j));
    if (j < 3) EXPECT_TRUE((together.col(j).array() == alone.array()).all()) << j;
    EXPECT_TRUE((five.col(j).array() == alone.array()).all()) << j;
  }
  EXPECT_LT(relative_difference(five, eigens.solve(B)), 1e-12);
}

TEST(SupernodalCholesky, ExplicitZerosInThePatternAreKept) {
  const SpMat full = random_block_spd(60, 4, 3, 21);
  SpMat holes = full;
  for (Eigen::Index k = 0; k < holes.nonZeros(); k += 7)
    if (holes.innerIndexPtr()[k] != 0) holes.valuePtr()[k] *= 0.0;  // zeros, the pattern unchanged
  for (Eigen::Index c = 0; c < holes.cols(); ++c) holes.coeffRef(c, c) = full.coeff(c, c);
  SupernodalCholesky s;
  s.analyse(full, {});
  s.factorize(holes);
  const Eigen::SimplicialLDLT<SpMat> eigens(holes);
  const Eigen::MatrixXd B = random_columns(full.rows(), 3);
  EXPECT_LT(relative_difference(s.solve(B), eigens.solve(B)), 1e-10);
}

TEST(SupernodalCholesky, BadInputGivesClearErrors) {
  SpMat A = random_block_spd(20, 4, 2, 3);
  SupernodalCholesky s;
  EXPECT_THROW(s.factorize(A), Error);  // before an analysis
  s.analyse(A, {});
  SpMat indefinite = A;
  indefinite.coeffRef(37, 37) = -5.0;
  try {
    s.factorize(indefinite);
    FAIL() << "an indefinite matrix was factorised";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s.solve(Eigen::MatrixXd::Ones(A.rows(), 3)), Error);  // the failed factor is not used
  const SpMat other = random_block_spd(20, 4, 2, 4);
  try {
    s.factorize(other);
    FAIL() << "a matrix of another pattern was factorised";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pattern"), std::string::npos) << e.what();
  }
  s.factorize(A);
  EXPECT_THROW(s.solve(Eigen::MatrixXd::Ones(A.rows() + 1, 3)), Error);
  EXPECT_THROW(s.analyse(SpMat(8, 4), {}), Error);
  EXPECT_THROW(s.analyse(A, {0, 0, 1}), Error);  // not a permutation
}

TEST(SupernodalCholesky, SupernodesCoverTheVertexBlocks) {
  const SpMat A = nicp_system(test_data::ellipsoid(30, 60), 2.0);
  const SupernodalAnalysis a = analyse_supernodal(A, block_nested_dissection(A, 4));
  // every 4x4 vertex block is dense, so no supernode has fewer than 4 columns, and merging makes
  // most of them larger
  double columns = 0;
  for (int s = 0; s < a.supernodes(); ++s) {
    EXPECT_GE(a.first_column[s + 1] - a.first_column[s], 4);
    columns += a.first_column[s + 1] - a.first_column[s];
  }
  EXPECT_GT(columns / a.supernodes(), 8.0);
  // a postorder of the given order: still a permutation
  std::vector<int> sorted = a.order;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < static_cast<int>(sorted.size()); ++k) ASSERT_EQ(sorted[k], k);
}

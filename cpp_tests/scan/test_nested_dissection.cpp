// The block nested-dissection ordering of the non-rigid ICP's normal equations.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#include "hyojo/error.hpp"
#include "hyojo/scan/nested_dissection.hpp"
#include "scan/nicp_like_matrix.hpp"

using namespace hyojo;
using namespace hyojo::registration;

TEST(NestedDissection, IsAPermutationThatKeepsEachBlockTogether) {
  const SpMat A = nicp_like_matrix(30);
  const std::vector<int> order = block_nested_dissection(A, 4);
  ASSERT_EQ(order.size(), static_cast<size_t>(A.rows()));
  std::vector<int> seen(order.size(), 0);
  for (int k : order) {
    ASSERT_GE(k, 0);
    ASSERT_LT(k, A.rows());
    ++seen[static_cast<size_t>(k)];
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), A.rows());
  for (size_t k = 0; k < order.size(); k += 4) {
    EXPECT_EQ(order[k] % 4, 0);
    for (int b = 1; b < 4; ++b) EXPECT_EQ(order[k + b], order[k] + b);
  }
  // Not the identity: the grid's natural order is a poor one.
  std::vector<int> identity(order.size());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_NE(order, identity);
}

TEST(NestedDissection, SolvesLikeAmdWithLessFill) {
  const SpMat A = nicp_like_matrix(60);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower, BlockNestedDissection<4>> nd(A);
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> amd(A);
  ASSERT_EQ(nd.info(), Eigen::Success);
  ASSERT_EQ(amd.info(), Eigen::Success);
  const Eigen::MatrixXd x_nd = nd.solve(B), x_amd = amd.solve(B);
  EXPECT_LT((x_nd - x_amd).norm(), 1e-8 * x_amd.norm());
  const SpMat full = A.selfadjointView<Eigen::Lower>();
  EXPECT_LT((full * x_nd - B).norm(), 1e-8 * B.norm());
  // The factorisation's work: the sum over L's columns of their squared entry counts.
  auto work = [](const auto& solver) {
    const auto& L = solver.matrixL().nestedExpression();
    double w = 0;
    for (Eigen::Index c = 0; c < L.outerSize(); ++c) {
      const double count = static_cast<double>(L.outerIndexPtr()[c + 1] - L.outerIndexPtr()[c]);
      w += count * count;
    }
    return w;
  };
  std::printf("factorisation work: nested dissection %.3g, AMD %.3g\n", work(nd), work(amd));
  EXPECT_LT(work(nd), 0.95 * work(amd));  // 0.89 here; on the ICT head template the factorisation takes half the time
}

TEST(NestedDissection, SmallOrBlockDiagonalMatricesKeepTheirOrder) {
  SpMat diag(8, 8);
  diag.setIdentity();
  EXPECT_EQ(block_nested_dissection(diag, 4), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  SpMat blockdiag(40, 40);
  blockdiag.setIdentity();
  const std::vector<int> order = block_nested_dissection(blockdiag, 4);
  for (int k = 0; k < 40; ++k) EXPECT_EQ(order[k], k);
}

TEST(NestedDissection, ASizeThatIsNoMultipleOfTheBlockThrows) {
  SpMat A(10, 10);
  A.setIdentity();
  EXPECT_THROW(block_nested_dissection(A, 4), Error);
  EXPECT_THROW(block_nested_dissection(SpMat(8, 4), 4), Error);
}

// Two scans register at a time (register_database's jobs): METIS keeps its random generator in
// globals, so orderings computed at the same time must still be the ones computed alone, or the
// same scan registers differently with one job and with two.
TEST(NestedDissection, OrdersComputedAtTheSameTimeAreTheOnesComputedAlone) {
  const SpMat A = nicp_like_matrix(60);
  const std::vector<int> alone = block_nested_dissection(A, 4);
  constexpr int kThreads = 4, kRounds = 8;
  std::vector<int> different(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int r = 0; r < kRounds; ++r) different[t] += block_nested_dissection(A, 4) != alone;
    });
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(different[t], 0) << "thread " << t;
}

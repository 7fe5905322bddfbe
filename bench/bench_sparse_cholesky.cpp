// The non-rigid ICP's factorisation and solve on a template's normal equations: the supernodal
// Cholesky against Eigen's SimplicialLDLT (the solver it replaced), both in METIS's nested
// dissection order, timed alternately in one run so the ratio survives a loaded machine.
// Usage: bench_sparse_cholesky TEMPLATE.obj [ROUNDS]; prints markdown table rows.
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/scan/ldlt_rows.hpp"
#include "hyojo/scan/nested_dissection.hpp"
#include "hyojo/scan/supernodal_cholesky.hpp"
#include "scan/nicp_like_matrix.hpp"

using namespace hyojo::registration;

namespace {

double seconds(const std::function<void()>& work) {
  const auto t = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s TEMPLATE.obj [ROUNDS]\n", argv[0]);
    return 2;
  }
  const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const hyojo::Mesh mesh = hyojo::read_mesh(argv[1]);
  const SpMat A = nicp_system(mesh, 1.0);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);

  Eigen::SimplicialLDLT<SpMat, Eigen::Lower, BlockNestedDissection<4>> eigens;
  SupernodalCholesky ours;
  const double eigen_analysis = seconds([&] { eigens.analyzePattern(A); });
  const double our_analysis = seconds([&] { ours.analyse(A, block_nested_dissection(A, 4)); });
  double eigen_factor = 1e30, our_factor = 1e30, eigen_solve = 1e30, our_solve = 1e30;
  Eigen::MatrixXd x_eigen, x_ours;
  for (int r = 0; r < rounds; ++r) {  // best of each, taken alternately
    eigen_factor = std::min(eigen_factor, seconds([&] { eigens.factorize(A); }));
    our_factor = std::min(our_factor, seconds([&] { ours.factorize(A); }));
    eigen_solve = std::min(eigen_solve, seconds([&] { x_eigen = solve_rows(eigens, B); }));
    our_solve = std::min(our_solve, seconds([&] { x_ours = ours.solve(B); }));
  }
  if (eigens.info() != Eigen::Success) {
    std::fprintf(stderr, "Eigen could not factorise the system\n");
    return 1;
  }
  const double difference = (x_ours - x_eigen).norm() / x_eigen.norm();
  const auto& a = *ours.analysis();
  std::printf("| factorising the ICP's normal equations of the %lld-vertex template (%lld unknowns, METIS order) | "
              "%.3f s | Eigen's SimplicialLDLT (%lld entries in L) | %.3f s | %.2fx as fast (%d supernodes, %.1f "
              "million stored values) |\n",
              static_cast<long long>(mesh.vertex_count()), static_cast<long long>(A.rows()), our_factor,
              static_cast<long long>(eigens.matrixL().nestedExpression().nonZeros()), eigen_factor,
              eigen_factor / our_factor, a.supernodes(), a.factor_values() / 1e6);
  std::printf("| solving it for x, y and z | %.4f s | the same, one pass each way | %.4f s | %.2fx as fast "
              "(solutions %.1e apart, relative) |\n",
              our_solve, eigen_solve, eigen_solve / our_solve, difference);
  std::printf("| its ordering and symbolic analysis (once per template) | %.3f s | Eigen's analysis | %.3f s | %.2fx the time |\n",
              our_analysis, eigen_analysis, our_analysis / eigen_analysis);
  return 0;
}

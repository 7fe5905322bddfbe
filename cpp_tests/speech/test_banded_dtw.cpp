// Banded time warping: it finds the warp of a stretched copy, matches the full computation, and
// evaluates a small share of the cells on long sequences.
#include <gtest/gtest.h>

#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/speech/banded_dtw.hpp"

using namespace hyojo;
using namespace hyojo::speech;

namespace {

// A smooth 3-dimensional trajectory sampled at `n` points of "time" warp(s) for s in [0, 1].
Eigen::MatrixXf trajectory(int n, double (*warp)(double)) {
  Eigen::MatrixXf x(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = warp(double(i) / (n - 1)) * 40.0;
    x.row(i) << float(std::sin(t)), float(std::cos(0.7 * t)), float(std::sin(0.31 * t + 1));
  }
  return x;
}

double straight(double s) { return s; }
double bent(double s) { return s < 0.5 ? 1.4 * s : 0.7 + 0.6 * (s - 0.5); }  // faster, then slower

}  // namespace

TEST(BandedDtw, RecoversAKnownWarp) {
  const int n = 3000, m = 2000;
  const Eigen::MatrixXf a = trajectory(n, bent), b = trajectory(m, straight);
  const DtwPath path = banded_dtw(a, b, 16);
  EXPECT_EQ(path.steps.front(), std::make_pair(0, 0));
  EXPECT_EQ(path.steps.back(), std::make_pair(n - 1, m - 1));
  double worst = 0.0;
  for (const auto& [i, j] : path.steps) {
    // row i of a is at time bent(i / (n-1)); b's row with that time is j*
    const double truth = bent(double(i) / (n - 1)) * (m - 1);
    worst = std::max(worst, std::fabs(j - truth));
  }
  EXPECT_LT(worst, 3.0);
  EXPECT_LT(path.cells, size_t(n) * m / 10);  // the band, not the square
}

TEST(BandedDtw, SameCostAsTheFullSquareWhereBothFit) {
  const Eigen::MatrixXf a = trajectory(700, bent), b = trajectory(500, straight);
  const DtwPath banded = banded_dtw(a, b, 16, 100), full = banded_dtw(a, b, 0);
  EXPECT_EQ(full.cells, size_t(700) * 500);
  EXPECT_NEAR(banded.mean_cost, full.mean_cost, 1e-3 * full.mean_cost + 1e-4);
  EXPECT_THROW(banded_dtw(Eigen::MatrixXf(0, 3), b), Error);
  EXPECT_THROW(banded_dtw(a, Eigen::MatrixXf(5, 2)), Error);
}

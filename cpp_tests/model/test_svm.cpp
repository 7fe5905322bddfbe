// The libsvm wrapper: decisions, gradients and probabilities from the plain-array model.
#include <gtest/gtest.h>

#include <random>

#include "hyojo/model/svm.hpp"

using namespace hyojo;

namespace {

// Two Gaussian blobs in 3D, at -c and +c.
void blobs(int per_class, Eigen::MatrixXd& x, std::vector<int>& y, double spread = 0.3, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, spread);
  const Eigen::Vector3d c(1.0, -0.5, 0.25);
  x.resize(2 * per_class, 3);
  y.clear();
  for (int i = 0; i < 2 * per_class; ++i) {
    const int label = i < per_class ? 1 : -1;
    x.row(i) = (label * c + Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).transpose();
    y.push_back(label);
  }
}

}  // namespace

TEST(Svm, LinearModelSeparatesAndItsPrimalWeightAgrees) {
  Eigen::MatrixXd x;
  std::vector<int> y;
  blobs(20, x, y);
  SvmParams p;
  p.kernel = SvmKernel::Linear;
  const SvmModel m = train_svm(x, y, p);
  ASSERT_EQ(m.labels, (std::vector<int>{1, -1}));  // +1 first, so a positive decision means +1
  const Eigen::VectorXd w = m.primal_weight();
  EXPECT_GT(w.normalized().dot(Eigen::Vector3d(1.0, -0.5, 0.25).normalized()), 0.9);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const double f = m.decision(x.row(i).transpose());
    EXPECT_EQ(f > 0, y[i] > 0) << i;
    EXPECT_NEAR(f, w.dot(x.row(i).transpose()) - m.rho[0], 1e-9);
  }
}

TEST(Svm, RbfGradientMatchesFiniteDifferences) {
  Eigen::MatrixXd x;
  std::vector<int> y;
  blobs(15, x, y, 0.5);
  SvmParams p;
  p.gamma = 0.7;
  const SvmModel m = train_svm(x, y, p);
  const Eigen::Vector3d at(0.2, 0.1, -0.3);
  const Eigen::VectorXd g = m.decision_gradient(at);
  const double h = 1e-6;
  for (int d = 0; d < 3; ++d) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(d) * h;
    EXPECT_NEAR(g[d], (m.decision(at + e) - m.decision(at - e)) / (2 * h), 1e-5) << d;
  }
}

TEST(Svm, MulticlassProbabilitiesSumToOneAndPickTheClass) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 0.2);
  const Eigen::Vector2d centres[3] = {{0, 0}, {2, 0}, {0, 2}};
  Eigen::MatrixXd x(60, 2);
  std::vector<int> y;
  for (int i = 0; i < 60; ++i) {
    const int c = (i * 7) % 3;  // classes interleaved, so libsvm's label order is its own
    x.row(i) = (centres[c] + Eigen::Vector2d(normal(rng), normal(rng))).transpose();
    y.push_back(10 + c);
  }
  SvmParams p;
  p.probability = true;
  const SvmModel m = train_svm(x, y, p);
  ASSERT_EQ(m.labels.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    const Eigen::VectorXd probs = m.probabilities(centres[c]);
    EXPECT_NEAR(probs.sum(), 1.0, 1e-9);
    Eigen::Index best = 0;
    probs.maxCoeff(&best);
    EXPECT_EQ(m.labels[best], 10 + c);
    EXPECT_EQ(m.predict(centres[c]), 10 + c);
  }
}

TEST(Svm, UnscalingGivesTheModelOfRawFeatures) {
  Eigen::MatrixXd x;
  std::vector<int> y;
  blobs(12, x, y, 0.6);
  x *= 40.0;  // raw features far from unit scale
  const double s = feature_scale(x);
  EXPECT_GT(s, 10.0);
  for (SvmKernel kernel : {SvmKernel::Rbf, SvmKernel::Linear}) {
    SvmParams p;
    p.kernel = kernel;
    p.gamma = 0.5;
    const Eigen::MatrixXd scaled = x / s;
    const SvmModel on_scaled = train_svm(scaled, y, p);
    SvmModel on_raw = on_scaled;
    unscale_svm(on_raw, s);
    for (Eigen::Index i = 0; i < x.rows(); i += 5)
      EXPECT_NEAR(on_raw.decision(x.row(i).transpose()), on_scaled.decision(scaled.row(i).transpose()), 1e-9);
  }
}

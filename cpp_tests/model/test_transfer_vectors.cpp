// Transfer vectors: on separable data each points from the other classes toward its class,
// and the RBF path stays on the class side of the boundary.
#include <gtest/gtest.h>

#include <random>

#include "hyojo/model/transfer_vectors.hpp"

using namespace hyojo;

namespace {

struct Blobs {
  Eigen::MatrixXd x;
  std::vector<int> labels, subjects;
  Eigen::MatrixXd centers;
};

Blobs make_blobs(int classes, int per_class, int dims, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Blobs b;
  b.centers = Eigen::MatrixXd::Zero(classes, dims);
  for (int c = 0; c < classes; ++c) b.centers(c, c % dims) = 4.0 * (c / dims + 1);
  b.x.resize(classes * per_class, dims);
  for (int s = 0; s < per_class; ++s)
    for (int c = 0; c < classes; ++c) {
      const int row = s * classes + c;
      for (int j = 0; j < dims; ++j) b.x(row, j) = b.centers(c, j) + spread * normal(rng);
      b.labels.push_back(c);
      b.subjects.push_back(s);
    }
  return b;
}

Eigen::VectorXd rest_mean(const Blobs& b, int c) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(b.x.cols());
  int n = 0;
  for (Eigen::Index i = 0; i < b.x.rows(); ++i)
    if (b.labels[i] != c) m += b.x.row(i).transpose(), ++n;
  return m / n;
}

}  // namespace

class TransferMethods : public ::testing::TestWithParam<TransferMethod> {};

TEST_P(TransferMethods, PointsFromTheOthersTowardTheClass) {
  const Blobs b = make_blobs(4, 12, 5, 0.6, 11);
  TransferOptions options;
  options.method = GetParam();
  const auto tv = fit_transfer_vectors(b.x, b.labels, b.subjects, 4, options);
  ASSERT_EQ(tv.size(), 4u);
  for (int c = 0; c < 4; ++c) {
    const Eigen::VectorXd toward = (b.centers.row(c).transpose() - rest_mean(b, c)).normalized();
    EXPECT_NEAR(tv[c].direction.norm(), 1.0, 1e-9);
    EXPECT_GT(tv[c].direction.dot(toward), 0.5) << "class " << c;
    EXPECT_GT(tv[c].delta, 0.0);
    // Moving along the transfer field takes the class mean further from the other classes.
    const Eigen::VectorXd moved = tv[c].centroid + tv[c].offset(2.0);
    EXPECT_GT((moved - rest_mean(b, c)).norm(), (tv[c].centroid - rest_mean(b, c)).norm()) << "class " << c;
    EXPECT_NEAR(tv[c].offset(0.0).norm(), 0.0, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(All, TransferMethods,
                         ::testing::Values(TransferMethod::SvmLinear, TransferMethod::SvmRbf, TransferMethod::Lda));

TEST(TransferRbf, PathStaysOnTheClassSideAndLeavesTheOthersBehind) {
  const Blobs b = make_blobs(3, 15, 4, 0.8, 5);
  TransferOptions options;
  options.method = TransferMethod::SvmRbf;
  const auto tv = fit_transfer_vectors(b.x, b.labels, b.subjects, 3, options);
  for (int c = 0; c < 3; ++c) {
    ASSERT_FALSE(tv[c].svm.empty());
    EXPECT_GT(tv[c].cv_balanced_accuracy, 0.9);
    EXPECT_GT(tv[c].svm.decision(tv[c].centroid), 0.0) << "class " << c << " centroid";
    double previous_distance = (tv[c].centroid - rest_mean(b, c)).norm();
    for (double q = 0.25; q <= 3.0; q += 0.25) {
      const Eigen::VectorXd point = tv[c].centroid + tv[c].offset(q);
      EXPECT_GT(tv[c].svm.decision(point), 0.0) << "class " << c << " q=" << q;
      const double distance = (point - rest_mean(b, c)).norm();
      EXPECT_GT(distance, previous_distance) << "class " << c << " q=" << q;
      previous_distance = distance;
    }
    // The path is followed by arc length: |offset(q)| <= q * delta, equal for a straight path.
    EXPECT_LE(tv[c].offset(2.0).norm(), 2.0 * tv[c].delta + 1e-9);
    EXPECT_GT(tv[c].offset(2.0).norm(), 0.5 * tv[c].delta);
  }
}

TEST(TransferLinear, GivenParametersAreUsed) {
  const Blobs b = make_blobs(3, 8, 3, 0.5, 9);
  TransferOptions options;
  options.method = TransferMethod::SvmLinear;
  options.C = 3.0;
  options.delta = 0.7;
  const auto tv = fit_transfer_vectors(b.x, b.labels, b.subjects, 3, options);
  for (const auto& t : tv) {
    EXPECT_EQ(t.C, 3.0);
    EXPECT_EQ(t.delta, 0.7);
    EXPECT_NEAR(t.offset(2.0).norm(), 1.4, 1e-9);  // straight line: exactly q * delta
  }
}

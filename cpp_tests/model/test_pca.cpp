// PCA: the snapshot method against a full SVD, component selection and reconstruction.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "hyojo/error.hpp"
#include "hyojo/model/pca.hpp"

using namespace hyojo;

namespace {

RowMatrixXf low_rank_samples(int n, int d, int rank, unsigned seed) {
  std::srand(seed);
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, rank);
  Eigen::MatrixXf b = Eigen::MatrixXf::Random(rank, d);
  for (int r = 0; r < rank; ++r) a.col(r) *= float(rank - r);  // distinct variances
  RowMatrixXf x = a * b;
  x.rowwise() += Eigen::RowVectorXf::LinSpaced(d, -1.f, 2.f);
  return x;
}

}  // namespace

TEST(Pca, SnapshotMatchesFullSvd) {
  const RowMatrixXf x = low_rank_samples(40, 900, 12, 1);
  const Pca pca = fit_pca(x, PcaOptions{12, 0.0});
  ASSERT_EQ(pca.basis.rows(), 12);

  Eigen::MatrixXd centered = x.cast<double>().rowwise() - x.cast<double>().colwise().mean();
  Eigen::BDCSVD<Eigen::MatrixXd> svd(centered, Eigen::ComputeThinV);
  for (int k = 0; k < 12; ++k) {
    const double expected = svd.singularValues()[k] * svd.singularValues()[k] / (x.rows() - 1);
    EXPECT_NEAR(pca.variances[k], expected, 1e-4 * expected) << "component " << k;
    const double cosine = std::abs(pca.basis.row(k).cast<double>().dot(svd.matrixV().col(k)));
    EXPECT_NEAR(cosine, 1.0, 1e-4) << "component " << k;
  }
  // Orthonormal rows.
  const Eigen::MatrixXf gram = pca.basis * pca.basis.transpose();
  EXPECT_TRUE(gram.isApprox(Eigen::MatrixXf::Identity(12, 12), 1e-4f));
}

TEST(Pca, FullRankReconstructionIsExact) {
  const RowMatrixXf x = low_rank_samples(30, 300, 8, 2);
  const Pca pca = fit_pca(x, PcaOptions{0, 1.0});
  EXPECT_EQ(pca.basis.rows(), 8);  // the rank, not n - 1
  const Eigen::MatrixXd f = pca.project(x);
  for (int i = 0; i < x.rows(); ++i) {
    const Eigen::VectorXf back = pca.reconstruct(f.row(i).transpose());
    EXPECT_LT((back - x.row(i).transpose()).norm(), 1e-3f * x.row(i).norm()) << "sample " << i;
  }
}

TEST(Pca, ExplainedVarianceChoosesSmallestK) {
  const RowMatrixXf x = low_rank_samples(50, 200, 10, 3);
  const Pca full = fit_pca(x, PcaOptions{0, 1.0});
  const Pca part = fit_pca(x, PcaOptions{0, 0.9});
  ASSERT_LT(part.basis.rows(), full.basis.rows());
  EXPECT_GE(part.explained(), 0.9 - 1e-9);
  const double without_last = (part.variances.sum() - part.variances[part.variances.size() - 1]) / part.total_variance;
  EXPECT_LT(without_last, 0.9);
}

TEST(Pca, CovarianceMethodAgreesWhenSamplesOutnumberDimensions) {
  const RowMatrixXf x = low_rank_samples(120, 20, 20, 4);
  const Pca pca = fit_pca(x, PcaOptions{5, 0.0});
  const RowMatrixXf xt = x.leftCols(20);
  Eigen::MatrixXd centered = xt.cast<double>().rowwise() - xt.cast<double>().colwise().mean();
  Eigen::BDCSVD<Eigen::MatrixXd> svd(centered, Eigen::ComputeThinV);
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(std::abs(pca.basis.row(k).cast<double>().dot(svd.matrixV().col(k))), 1.0, 1e-4);
}

TEST(Pca, RejectsTooFewOrNonFiniteSamples) {
  EXPECT_THROW(fit_pca(RowMatrixXf::Ones(1, 6), PcaOptions{}), Error);
  RowMatrixXf bad = RowMatrixXf::Random(5, 6);
  bad(2, 3) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(fit_pca(bad, PcaOptions{}), Error);
}

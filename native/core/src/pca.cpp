// PCA by the snapshot method: with a few hundred samples of ~40k coordinates, the n x n Gram
// matrix is tiny, and its product is one BLAS syrk call.
#include "hyojo/pca.hpp"

#include <algorithm>

#include "hyojo/error.hpp"

namespace hyojo {

Eigen::MatrixXd Pca::project(const Eigen::Ref<const RowMatrixXf>& samples) const {
  if (samples.cols() != mean.size())
    throw Error("PCA projection: sample has " + std::to_string(samples.cols()) +
                " values, the model expects " + std::to_string(mean.size()));
  RowMatrixXf centered = samples.rowwise() - mean.transpose();
  return (centered * basis.transpose()).cast<double>();
}

Eigen::VectorXf Pca::reconstruct(const Eigen::Ref<const Eigen::VectorXd>& coefficients) const {
  if (coefficients.size() != basis.rows())
    throw Error("PCA reconstruction: got " + std::to_string(coefficients.size()) +
                " coefficients, the model has " + std::to_string(basis.rows()) + " components");
  return mean + basis.transpose() * coefficients.cast<float>();
}

namespace {

int choose_components(const Eigen::VectorXd& variances, double total, const PcaOptions& options) {
  // The Gram matrix is accumulated in float: directions whose variance is below ~1e-5 of the
  // largest are rounding noise, and lifting them would give non-orthogonal basis vectors.
  const double tolerance = variances.size() ? 1e-5 * variances[0] : 0.0;
  const int rank = static_cast<int>((variances.array() > tolerance).count());
  (void)total;
  if (options.components > 0) return std::max(1, std::min(options.components, rank));
  if (!(options.variance > 0.0 && options.variance <= 1.0))
    throw Error("PCA: explained variance must be in (0, 1], got " + std::to_string(options.variance));
  double sum = 0.0;
  for (int k = 0; k < rank; ++k) {
    sum += variances[k];
    if (sum >= options.variance * total * (1.0 - 1e-12)) return k + 1;
  }
  return std::max(1, rank);
}

}  // namespace

Pca fit_pca(const Eigen::Ref<const RowMatrixXf>& samples, const PcaOptions& options) {
  const Eigen::Index n = samples.rows(), d = samples.cols();
  if (n < 2) throw Error("PCA needs at least 2 samples, got " + std::to_string(n));
  if (!samples.allFinite()) throw Error("PCA: samples contain NaN or infinite values");

  Pca pca;
  pca.mean = samples.colwise().mean().transpose();
  const RowMatrixXf centered = samples.rowwise() - pca.mean.transpose();

  Eigen::VectorXd eigenvalues;  // ascending, of the Gram or covariance matrix (times n-1)
  Eigen::MatrixXd eigenvectors;
  if (n <= d) {
    Eigen::MatrixXf gram = Eigen::MatrixXf::Zero(n, n);
    gram.selfadjointView<Eigen::Lower>().rankUpdate(centered);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        gram.cast<double>().selfadjointView<Eigen::Lower>());
    eigenvalues = eig.eigenvalues();
    eigenvectors = eig.eigenvectors();
  } else {
    Eigen::MatrixXf cov = Eigen::MatrixXf::Zero(d, d);
    cov.selfadjointView<Eigen::Lower>().rankUpdate(centered.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        cov.cast<double>().selfadjointView<Eigen::Lower>());
    eigenvalues = eig.eigenvalues();
    eigenvectors = eig.eigenvectors();
  }
  const Eigen::VectorXd descending = eigenvalues.reverse().cwiseMax(0.0) / double(n - 1);
  pca.total_variance = descending.sum();
  const int k = choose_components(descending, pca.total_variance, options);
  pca.variances = descending.head(k);

  const Eigen::Index m = eigenvalues.size();
  Eigen::MatrixXf top(m, k);  // leading eigenvectors, largest first
  for (int j = 0; j < k; ++j) top.col(j) = eigenvectors.col(m - 1 - j).cast<float>();
  if (n <= d) {
    // U_k = Xc^T v_k / sqrt(lambda_k): the snapshot eigenvectors lifted to sample space.
    pca.basis = top.transpose() * centered;
    for (int j = 0; j < k; ++j) {
      const float norm = pca.basis.row(j).norm();
      if (norm > 0) pca.basis.row(j) /= norm;
    }
  } else {
    pca.basis = top.transpose();
  }
  // A fixed sign per component (largest coordinate positive) makes models reproducible.
  for (int j = 0; j < k; ++j) {
    Eigen::Index arg;
    pca.basis.row(j).cwiseAbs().maxCoeff(&arg);
    if (pca.basis(j, arg) < 0) pca.basis.row(j) *= -1.f;
  }
  return pca;
}

}  // namespace hyojo

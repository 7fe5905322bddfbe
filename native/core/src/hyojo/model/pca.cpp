// PCA by the snapshot method: with a few hundred samples of ~40k coordinates, the n x n Gram
// matrix is tiny, and its product is one BLAS syrk call.
#include "hyojo/model/pca.hpp"

#include <algorithm>
#include <vector>

#include "hyojo/error.hpp"

// LAPACK's MRRR symmetric eigensolver, from the OpenBLAS the core links (blocked and threaded,
// several times faster than Eigen's scalar solver on the 280 x 280 Gram matrix).
extern "C" void dsyevr_(const char* jobz, const char* range, const char* uplo, const int* n, double* a,
                        const int* lda, const double* vl, const double* vu, const int* il, const int* iu,
                        const double* abstol, int* m, double* w, double* z, const int* ldz, int* isuppz,
                        double* work, const int* lwork, int* iwork, const int* liwork, int* info);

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

namespace {

// Eigenvalues of a symmetric matrix (ascending, lower triangle used) and, when `top` > 0, the
// eigenvectors of the `top` largest ones (ascending too). Asking for only the needed vectors
// halves the eigensolver's time on the Gram matrix.
void symmetric_eigen(Eigen::MatrixXd a, int top, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
  const int n = static_cast<int>(a.rows());
  const int il = n - std::max(top, 1) + 1;
  std::vector<int> support(2 * std::max(1, n));
  Eigen::VectorXd w(n);
  vectors.resize(n, std::max(top, 1));
  int found = 0, info = 0, lwork = -1, liwork = -1, iwork_query = 0;
  double work_query = 0, unused = 0, tolerance = 0;
  const char* job = top > 0 ? "V" : "N";
  const char* range = top > 0 ? "I" : "A";
  dsyevr_(job, range, "L", &n, a.data(), &n, &unused, &unused, &il, &n, &tolerance, &found, w.data(),
          vectors.data(), &n, support.data(), &work_query, &lwork, &iwork_query, &liwork, &info);
  lwork = static_cast<int>(work_query);
  liwork = iwork_query;
  std::vector<double> work(lwork);
  std::vector<int> iwork(liwork);
  dsyevr_(job, range, "L", &n, a.data(), &n, &unused, &unused, &il, &n, &tolerance, &found, w.data(),
          vectors.data(), &n, support.data(), work.data(), &lwork, iwork.data(), &liwork, &info);
  if (info != 0 || found != (top > 0 ? top : n))
    throw Error("PCA: the eigensolver did not converge (LAPACK info " + std::to_string(info) + ")");
  values = w.head(found);
}

}  // namespace

Pca fit_pca(const Eigen::Ref<const RowMatrixXf>& samples, const PcaOptions& options) {
  const Eigen::Index n = samples.rows(), d = samples.cols();
  if (n < 2) throw Error("PCA needs at least 2 samples, got " + std::to_string(n));
  Pca pca;

  Eigen::MatrixXd matrix;  // the centred Gram matrix (n <= d) or the covariance (times n-1)
  if (n <= d) {
    // Gram matrix of the raw samples (one BLAS syrk), centred afterwards in double:
    // Gc = J G J with J = I - 11^T/n, which saves centring a copy of the whole data.
    Eigen::MatrixXf gram_f = Eigen::MatrixXf::Zero(n, n);
    gram_f.selfadjointView<Eigen::Lower>().rankUpdate(samples);
    Eigen::MatrixXf gram_full = gram_f.selfadjointView<Eigen::Lower>();
    matrix = gram_full.cast<double>();
    const Eigen::VectorXd row_mean = matrix.rowwise().mean();
    const double grand_mean = row_mean.mean();
    matrix.rowwise() -= row_mean.transpose();
    matrix.colwise() -= row_mean;
    matrix.array() += grand_mean;
  } else {
    pca.mean = samples.colwise().mean().transpose();
    const RowMatrixXf centered = samples.rowwise() - pca.mean.transpose();
    Eigen::MatrixXf cov = Eigen::MatrixXf::Zero(d, d);
    cov.selfadjointView<Eigen::Lower>().rankUpdate(centered.transpose());
    Eigen::MatrixXf cov_full = cov.selfadjointView<Eigen::Lower>();
    matrix = cov_full.cast<double>();
  }
  // NaN and inf in any sample propagate into the Gram or covariance matrix.
  if (!matrix.allFinite()) throw Error("PCA: samples contain NaN or infinite values");
  Eigen::VectorXd eigenvalues;
  Eigen::MatrixXd eigenvectors;
  symmetric_eigen(matrix, 0, eigenvalues, eigenvectors);
  const Eigen::VectorXd descending = eigenvalues.reverse().cwiseMax(0.0) / double(n - 1);
  pca.total_variance = descending.sum();
  const int k = choose_components(descending, pca.total_variance, options);
  pca.variances = descending.head(k);
  symmetric_eigen(matrix, k, eigenvalues, eigenvectors);

  Eigen::MatrixXf top(matrix.rows(), k);  // leading eigenvectors, largest first
  for (int j = 0; j < k; ++j) top.col(j) = eigenvectors.col(k - 1 - j).cast<float>();
  if (n <= d) {
    // U_k = Xc^T v_k / |.|: the snapshot eigenvectors lifted to sample space. Xc^T v = X^T v - m (1.v),
    // and 1.v is ~0 for every non-null component, but the correction keeps it exact.
    // One pass over the data gives both the mean (first row) and X^T v for every component.
    Eigen::MatrixXf weights(n, k + 1);
    weights.col(0).setConstant(1.f / float(n));
    weights.rightCols(k) = top;
    RowMatrixXf lifted = weights.transpose() * samples;
    pca.mean = lifted.row(0).transpose();
    pca.basis = lifted.bottomRows(k);
    const Eigen::VectorXf ones_dot = top.colwise().sum().transpose();
    pca.basis -= ones_dot * pca.mean.transpose();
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

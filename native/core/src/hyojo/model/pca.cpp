// PCA by the snapshot method: with a few hundred samples of ~40k coordinates, the n x n Gram
// matrix is tiny, and its product is one BLAS syrk call.
#include "hyojo/model/pca.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hyojo/error.hpp"

// LAPACK, from the OpenBLAS the core links: the symmetric eigenproblem in its stages (what dsyevr
// does inside), so the Gram matrix is reduced to tridiagonal form once and only the kept
// eigenvectors are computed (MRRR) and transformed back.
extern "C" {
void dsytrd_(const char* uplo, const int* n, double* a, const int* lda, double* d, double* e, double* tau,
             double* work, const int* lwork, int* info);
void dsterf_(const int* n, double* d, double* e, int* info);
void dstemr_(const char* jobz, const char* range, const int* n, double* d, double* e, const double* vl,
             const double* vu, const int* il, const int* iu, int* m, double* w, double* z, const int* ldz,
             const int* nzc, int* isuppz, int* tryrac, double* work, const int* lwork, int* iwork,
             const int* liwork, int* info);
void dormtr_(const char* side, const char* uplo, const char* trans, const int* m, const int* n, const double* a,
             const int* lda, const double* tau, double* c, const int* ldc, double* work, const int* lwork,
             int* info);
}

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

void check_lapack(int info, const char* what) {
  if (info != 0) throw Error(std::string("PCA: LAPACK's ") + what + " failed (info " + std::to_string(info) + ")");
}

// A symmetric matrix reduced once to tridiagonal form T = Q^T A Q (its lower triangle is used and
// overwritten with Q's reflectors): all eigenvalues from T, then the vectors of the largest few.
class SymmetricEigen {
 public:
  explicit SymmetricEigen(Eigen::MatrixXd a) : a_(std::move(a)), n_(static_cast<int>(a_.rows())) {
    diagonal_.resize(n_);
    off_diagonal_.resize(std::max(1, n_ - 1));
    tau_.resize(std::max(1, n_ - 1));
    int info = 0, lwork = -1;
    double query = 0;
    dsytrd_("L", &n_, a_.data(), &n_, diagonal_.data(), off_diagonal_.data(), tau_.data(), &query, &lwork, &info);
    lwork = std::max(1, static_cast<int>(query));
    std::vector<double> work(lwork);
    dsytrd_("L", &n_, a_.data(), &n_, diagonal_.data(), off_diagonal_.data(), tau_.data(), work.data(), &lwork,
            &info);
    check_lapack(info, "dsytrd");
  }

  // All eigenvalues, ascending.
  Eigen::VectorXd values() const {
    Eigen::VectorXd d = diagonal_, e = off_diagonal_;
    int info = 0;
    dsterf_(&n_, d.data(), e.data(), &info);
    check_lapack(info, "dsterf");
    return d;
  }

  // The eigenvectors of the `top` largest eigenvalues (n x top, ascending like the values).
  Eigen::MatrixXd top_vectors(int top) const {
    Eigen::VectorXd d = diagonal_, e(n_), w(n_);
    e.head(n_ - 1) = off_diagonal_.head(n_ - 1);
    e[n_ - 1] = 0.0;
    Eigen::MatrixXd z(n_, top);
    const int il = n_ - top + 1;
    int found = 0, info = 0, tryrac = 1, lwork = -1, liwork = -1, iwork_query = 0;
    double work_query = 0, unused = 0;
    std::vector<int> support(2 * std::max(1, top));
    dstemr_("V", "I", &n_, d.data(), e.data(), &unused, &unused, &il, &n_, &found, w.data(), z.data(), &n_, &top,
            support.data(), &tryrac, &work_query, &lwork, &iwork_query, &liwork, &info);
    lwork = std::max(1, static_cast<int>(work_query));
    liwork = std::max(1, iwork_query);
    std::vector<double> work(lwork);
    std::vector<int> iwork(liwork);
    dstemr_("V", "I", &n_, d.data(), e.data(), &unused, &unused, &il, &n_, &found, w.data(), z.data(), &n_, &top,
            support.data(), &tryrac, work.data(), &lwork, iwork.data(), &liwork, &info);
    check_lapack(info, "dstemr");
    if (found != top) throw Error("PCA: the eigensolver found " + std::to_string(found) + " of " + std::to_string(top) + " vectors");
    // z <- Q z: back from the tridiagonal basis.
    lwork = -1;
    dormtr_("L", "L", "N", &n_, &top, a_.data(), &n_, tau_.data(), z.data(), &n_, &work_query, &lwork, &info);
    lwork = std::max(1, static_cast<int>(work_query));
    work.assign(lwork, 0.0);
    dormtr_("L", "L", "N", &n_, &top, a_.data(), &n_, tau_.data(), z.data(), &n_, work.data(), &lwork, &info);
    check_lapack(info, "dormtr");
    return z;
  }

 private:
  Eigen::MatrixXd a_;
  int n_;
  Eigen::VectorXd diagonal_, off_diagonal_, tau_;
};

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
  const SymmetricEigen eigen(matrix);
  const Eigen::VectorXd descending = eigen.values().reverse().cwiseMax(0.0) / double(n - 1);
  pca.total_variance = descending.sum();
  const int k = choose_components(descending, pca.total_variance, options);
  pca.variances = descending.head(k);
  const Eigen::MatrixXd eigenvectors = eigen.top_vectors(k);

  Eigen::MatrixXf top(matrix.rows(), k);  // leading eigenvectors, largest first
  for (int j = 0; j < k; ++j) top.col(j) = eigenvectors.col(k - 1 - j).cast<float>();
  if (n <= d) {
    // U_k = Xc^T v_k / |.|: the snapshot eigenvectors lifted to sample space. Xc^T v = X^T (v - mean(v) 1),
    // so centring each v (mean(v) is ~0 for every non-null component, but this keeps it exact) lifts
    // with the raw samples; one product gives the mean (last row) and every component at once.
    Eigen::MatrixXf weights(n, k + 1);
    weights.leftCols(k) = top.rowwise() - top.colwise().mean();
    weights.col(k).setConstant(1.f / float(n));
    pca.basis.noalias() = weights.transpose() * samples;
    pca.mean = pca.basis.row(k).transpose();
    pca.basis.conservativeResize(k, d);  // drops the mean's row; row-major, so in place
  } else {
    pca.basis = top.transpose();
  }
  // Unit rows with a fixed sign (largest coordinate positive, so models are reproducible), in one
  // pass each to find the norm and that coordinate and one to scale.
  for (int j = 0; j < k; ++j) {
    auto row = pca.basis.row(j);
    double squares = 0.0;
    float largest = 0.f;
    for (Eigen::Index c = 0; c < row.size(); ++c) {
      const float x = row[c];
      squares += double(x) * double(x);
      if (std::abs(x) > std::abs(largest)) largest = x;
    }
    if (squares > 0) row *= float((largest < 0 ? -1.0 : 1.0) / std::sqrt(squares));
  }
  return pca;
}

}  // namespace hyojo

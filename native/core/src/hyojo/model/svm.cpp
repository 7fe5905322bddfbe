// libsvm training and prediction on dense features.
#include "hyojo/model/svm.hpp"

#include <libsvm/svm.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>

#include "hyojo/error.hpp"

namespace hyojo {
namespace {

// libsvm prints to stdout by default and keeps its RNG in rand(); both are process-global,
// so training is serialised and reseeded for reproducible probability estimates.
std::mutex& libsvm_mutex() {
  static std::mutex m;
  return m;
}

void quiet(const char*) {}

// Dense rows as libsvm node lists (index 1..dims, then -1).
struct NodeRows {
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
  explicit NodeRows(const Eigen::Ref<const Eigen::MatrixXd>& x) {
    const Eigen::Index n = x.rows(), d = x.cols();
    nodes.resize(n * (d + 1));
    rows.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      svm_node* row = &nodes[i * (d + 1)];
      for (Eigen::Index j = 0; j < d; ++j) row[j] = {static_cast<int>(j + 1), x(i, j)};
      row[d] = {-1, 0.0};
      rows[i] = row;
    }
  }
};

double kernel_value(const SvmModel& m, const Eigen::Ref<const Eigen::VectorXd>& a,
                    const Eigen::Ref<const Eigen::VectorXd>& b) {
  if (m.kernel == SvmKernel::Linear) return a.dot(b);
  return std::exp(-m.gamma * (a - b).squaredNorm());
}

// A libsvm model struct that borrows this model's arrays, for libsvm's multiclass prediction.
struct BorrowedModel {
  svm_model model{};
  NodeRows sv;
  std::vector<double> coef_storage;
  std::vector<double*> coef_rows;
  std::vector<double> rho, prob_a, prob_b;
  std::vector<int> labels, counts;
  explicit BorrowedModel(const SvmModel& m) : sv(m.support_vectors) {
    const int classes = static_cast<int>(m.labels.size());
    const int l = static_cast<int>(m.support_vectors.rows());
    coef_storage.resize(static_cast<size_t>(classes - 1) * l);
    for (int c = 0; c < classes - 1; ++c) {
      for (int i = 0; i < l; ++i) coef_storage[static_cast<size_t>(c) * l + i] = m.coefficients(c, i);
      coef_rows.push_back(&coef_storage[static_cast<size_t>(c) * l]);
    }
    rho = m.rho;
    prob_a = m.prob_a;
    prob_b = m.prob_b;
    labels = m.labels;
    counts = m.class_sv_counts;
    model.param.svm_type = C_SVC;
    model.param.kernel_type = static_cast<int>(m.kernel);
    model.param.gamma = m.gamma;
    model.param.probability = prob_a.empty() ? 0 : 1;
    model.nr_class = classes;
    model.l = l;
    model.SV = sv.rows.data();
    model.sv_coef = coef_rows.data();
    model.rho = rho.data();
    model.probA = prob_a.empty() ? nullptr : prob_a.data();
    model.probB = prob_b.empty() ? nullptr : prob_b.data();
    model.label = labels.data();
    model.nSV = counts.data();
    model.free_sv = 0;
  }
};

}  // namespace

double SvmModel::decision(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double value = -rho.at(0);
  for (Eigen::Index i = 0; i < support_vectors.rows(); ++i)
    value += coefficients(0, i) * kernel_value(*this, support_vectors.row(i).transpose(), x);
  return value;
}

Eigen::VectorXd SvmModel::decision_gradient(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (kernel == SvmKernel::Linear) return primal_weight();
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(x.size());
  for (Eigen::Index i = 0; i < support_vectors.rows(); ++i) {
    const Eigen::VectorXd diff = x - support_vectors.row(i).transpose();
    gradient += coefficients(0, i) * std::exp(-gamma * diff.squaredNorm()) * (-2.0 * gamma) * diff;
  }
  return gradient;
}

Eigen::VectorXd SvmModel::primal_weight() const {
  return (coefficients.row(0) * support_vectors).transpose();
}

int SvmModel::predict(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  BorrowedModel borrowed(*this);
  NodeRows row(x.transpose());
  return static_cast<int>(svm_predict(&borrowed.model, row.rows[0]));
}

Eigen::VectorXd SvmModel::probabilities(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (prob_a.empty()) throw Error("SVM model was trained without probability estimates");
  BorrowedModel borrowed(*this);
  NodeRows row(x.transpose());
  Eigen::VectorXd p(labels.size());
  svm_predict_probability(&borrowed.model, row.rows[0], p.data());
  return p;
}

void check_svm(const SvmModel& m, Eigen::Index dims, const std::string& what) {
  auto require = [&](bool ok, const std::string& why) {
    if (!ok) throw Error(what + ": " + why);
  };
  require(m.kernel == SvmKernel::Linear || m.kernel == SvmKernel::Rbf, "unknown kernel");
  require(std::isfinite(m.gamma) && m.gamma >= 0, "gamma is negative or not finite");
  const size_t classes = m.labels.size();
  require(classes >= 2, "needs at least 2 class labels, has " + std::to_string(classes));
  require(std::set<int>(m.labels.begin(), m.labels.end()).size() == classes, "a class label appears twice");
  require(m.class_sv_counts.size() == classes, "class_sv_counts has " + std::to_string(m.class_sv_counts.size()) +
                                                   " entries for " + std::to_string(classes) + " classes");
  long long total = 0;
  for (int n : m.class_sv_counts) {
    require(n >= 0, "class_sv_counts has a negative count");
    total += n;
  }
  const Eigen::Index l = m.support_vectors.rows();
  require(total == l, "class_sv_counts add up to " + std::to_string(total) + " but there are " + std::to_string(l) +
                          " support vectors");
  require(m.support_vectors.cols() == dims, "support vectors have " + std::to_string(m.support_vectors.cols()) +
                                                " values each, expected " + std::to_string(dims));
  require(m.coefficients.rows() == static_cast<Eigen::Index>(classes - 1) && m.coefficients.cols() == l,
          "coefficients are " + std::to_string(m.coefficients.rows()) + " x " + std::to_string(m.coefficients.cols()) +
              ", expected " + std::to_string(classes - 1) + " x " + std::to_string(l));
  const size_t pairs = classes * (classes - 1) / 2;
  require(m.rho.size() == pairs, "rho has " + std::to_string(m.rho.size()) + " entries, expected " +
                                     std::to_string(pairs));
  require(m.prob_a.size() == m.prob_b.size() && (m.prob_a.empty() || m.prob_a.size() == pairs),
          "prob_a and prob_b need " + std::to_string(pairs) + " entries each (or none)");
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  require(m.support_vectors.allFinite() && m.coefficients.allFinite() && finite(m.rho) && finite(m.prob_a) &&
              finite(m.prob_b),
          "holds NaN or infinite numbers");
}

SvmModel train_svm(const Eigen::Ref<const Eigen::MatrixXd>& x, const std::vector<int>& y,
                   const SvmParams& params) {
  if (x.rows() != static_cast<Eigen::Index>(y.size()) || x.rows() < 2)
    throw Error("SVM training needs at least 2 labelled samples");
  NodeRows rows(x);
  std::vector<double> labels(y.begin(), y.end());
  svm_problem problem{};
  problem.l = static_cast<int>(y.size());
  problem.y = labels.data();
  problem.x = rows.rows.data();

  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = static_cast<int>(params.kernel);
  p.gamma = params.gamma;
  p.C = params.C;
  p.cache_size = 100;
  p.eps = 1e-4;
  p.shrinking = 1;
  p.probability = params.probability ? 1 : 0;
  int weight_label[1] = {1};
  double weight[1] = {params.positive_weight};
  if (params.positive_weight != 1.0) {
    p.nr_weight = 1;
    p.weight_label = weight_label;
    p.weight = weight;
  }
  if (const char* message = svm_check_parameter(&problem, &p))
    throw Error(std::string("SVM parameters rejected: ") + message);

  std::lock_guard<std::mutex> lock(libsvm_mutex());
  svm_set_print_string_function(&quiet);
  std::srand(12345);
  svm_model* trained = svm_train(&problem, &p);

  SvmModel m;
  m.kernel = params.kernel;
  m.gamma = params.gamma;
  const int classes = trained->nr_class, l = trained->l;
  const int dims = static_cast<int>(x.cols());
  m.labels.assign(trained->label, trained->label + classes);
  m.class_sv_counts.assign(trained->nSV, trained->nSV + classes);
  m.support_vectors = Eigen::MatrixXd::Zero(l, dims);
  for (int i = 0; i < l; ++i)
    for (const svm_node* node = trained->SV[i]; node->index != -1; ++node)
      m.support_vectors(i, node->index - 1) = node->value;
  m.coefficients.resize(classes - 1, l);
  for (int c = 0; c < classes - 1; ++c)
    for (int i = 0; i < l; ++i) m.coefficients(c, i) = trained->sv_coef[c][i];
  const int pairs = classes * (classes - 1) / 2;
  m.rho.assign(trained->rho, trained->rho + pairs);
  if (trained->probA) {
    m.prob_a.assign(trained->probA, trained->probA + pairs);
    m.prob_b.assign(trained->probB, trained->probB + pairs);
  }
  svm_free_and_destroy_model(&trained);

  // Normalise binary models so a positive decision always means label +1.
  if (classes == 2 && m.labels[0] != 1) {
    m.coefficients *= -1.0;
    m.rho[0] = -m.rho[0];
    std::swap(m.labels[0], m.labels[1]);
    std::swap(m.class_sv_counts[0], m.class_sv_counts[1]);
    // Platt: P(label0) = 1 / (1 + exp(A f + B)); with f -> -f the flipped label keeps A, negates B.
    if (!m.prob_b.empty()) m.prob_b[0] = -m.prob_b[0];
  }
  return m;
}

double feature_scale(const Eigen::Ref<const Eigen::MatrixXd>& features) {
  const Eigen::RowVectorXd mean = features.colwise().mean();
  const double variance = (features.rowwise() - mean).squaredNorm() / std::max<Eigen::Index>(1, features.size());
  return variance > 0 ? std::sqrt(variance) : 1.0;
}

void unscale_svm(SvmModel& model, double scale) {
  // Trained on x / s: K_rbf(x/s, y/s) = exp(-(gamma/s^2)|x-y|^2); K_lin(x/s, y/s) = (x.y)/s^2.
  model.support_vectors *= scale;
  if (model.kernel == SvmKernel::Rbf) model.gamma /= scale * scale;
  else model.coefficients /= scale * scale;
}

}  // namespace hyojo

// One-vs-rest transfer vectors in PCA space: linear SVM, RBF SVM (a curved path along the
// decision gradient) and Fisher LDA, with C and gamma picked by subject-grouped cross-validation.
#include "hyojo/model/transfer_vectors.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "hyojo/error.hpp"
#include "hyojo/model/grid_search.hpp"

namespace hyojo {

namespace {

constexpr int kPathStepsPerDelta = 8;  // RBF path: gradient re-evaluated 8 times per delta

double balanced_accuracy(const std::vector<int>& truth, const std::vector<int>& predicted) {
  int tp = 0, fn = 0, tn = 0, fp = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] > 0) (predicted[i] > 0 ? tp : fn)++;
    else (predicted[i] > 0 ? fp : tn)++;
  }
  const double tpr = tp + fn ? double(tp) / (tp + fn) : 0.0;
  const double tnr = tn + fp ? double(tn) / (tn + fp) : 0.0;
  return 0.5 * (tpr + tnr);
}

Eigen::MatrixXd select_rows(const Eigen::Ref<const Eigen::MatrixXd>& x, const std::vector<int>& rows) {
  Eigen::MatrixXd out(rows.size(), x.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(i) = x.row(rows[i]);
  return out;
}

// Subject-grouped cross-validated balanced accuracy of a binary SVM.
double cross_validate(const Eigen::MatrixXd& x, const std::vector<int>& y, const std::vector<int>& fold,
                      int folds, const SvmParams& params) {
  std::vector<int> truth, predicted;
  for (int k = 0; k < folds; ++k) {
    const FoldSplit split = fold_split(fold, k, y);
    if (!split.usable()) continue;
    const SvmModel m = train_svm(select_rows(x, split.train), split.train_labels, params);
    for (int i : split.test) {
      truth.push_back(y[i]);
      predicted.push_back(m.decision(x.row(i).transpose()) > 0 ? 1 : -1);
    }
  }
  return truth.empty() ? 0.0 : balanced_accuracy(truth, predicted);
}

Eigen::VectorXd normalized(const Eigen::VectorXd& v, const std::string& what) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n))
    throw Error("transfer vector for " + what + " is zero: the expression cannot be told apart "
                "from the others in this database");
  return v / n;
}

}  // namespace

TransferMethod transfer_method_from_name(const std::string& name) {
  if (name == "rbf") return TransferMethod::SvmRbf;
  if (name == "linear") return TransferMethod::SvmLinear;
  if (name == "lda") return TransferMethod::Lda;
  throw Error("unknown transfer method '" + name + "' (use rbf, linear or lda)");
}

std::string transfer_method_name(TransferMethod method) {
  switch (method) {
    case TransferMethod::SvmRbf: return "rbf";
    case TransferMethod::SvmLinear: return "linear";
    case TransferMethod::Lda: return "lda";
  }
  return "?";
}

Eigen::VectorXd TransferVector::offset(double q) const {
  if (method != TransferMethod::SvmRbf || svm.empty()) return q * delta * direction;
  const double length = std::abs(q) * delta;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(q) * kPathStepsPerDelta)));
  const double h = (q < 0 ? -length : length) / steps;
  Eigen::VectorXd point = centroid;
  Eigen::VectorXd heading = direction;
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd g = svm.decision_gradient(point);
    const double n = g.norm();
    // Follow the decision gradient while it leads away from the other expressions. Past the
    // class's decision maximum the RBF field turns back (or vanishes far from the support
    // vectors); the path then keeps its last heading instead of circling the maximum.
    if (n > 0 && g.dot(away) > 0) heading = g / n;
    point += h * heading;
  }
  return point - centroid;
}

namespace {

// One class against the rest: labels +1 inside, -1 outside, and both class means.
struct OneVsRest {
  std::vector<int> y;
  int positives = 0;
  Eigen::VectorXd mean_in, mean_out;
};

OneVsRest one_vs_rest(const Eigen::Ref<const Eigen::MatrixXd>& features, const std::vector<int>& labels, int c) {
  const Eigen::Index n = features.rows(), dims = features.cols();
  OneVsRest o;
  o.y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) o.positives += (o.y[i] = labels[i] == c ? 1 : -1) > 0;
  if (o.positives == 0 || o.positives == n)
    throw Error("transfer vectors: class " + std::to_string(c) + " needs samples inside and outside it");
  o.mean_in = Eigen::VectorXd::Zero(dims);
  o.mean_out = Eigen::VectorXd::Zero(dims);
  for (Eigen::Index i = 0; i < n; ++i) (o.y[i] > 0 ? o.mean_in : o.mean_out) += features.row(i).transpose();
  o.mean_in /= o.positives;
  o.mean_out /= double(n - o.positives);
  return o;
}

// Fisher's direction S_w^-1 (mean_in - mean_out).
Eigen::VectorXd lda_direction(const Eigen::Ref<const Eigen::MatrixXd>& features, const OneVsRest& o,
                              const std::string& what) {
  const Eigen::Index dims = features.cols();
  Eigen::MatrixXd within = Eigen::MatrixXd::Zero(dims, dims);
  for (Eigen::Index i = 0; i < features.rows(); ++i) {
    const Eigen::VectorXd d = features.row(i).transpose() - (o.y[i] > 0 ? o.mean_in : o.mean_out);
    within += d * d.transpose();
  }
  // A small ridge keeps S_w invertible when components outnumber samples of a class.
  within.diagonal().array() += 1e-3 * within.trace() / dims + 1e-12;
  return normalized(within.ldlt().solve(o.mean_in - o.mean_out), what);
}

// The SVM (C and gamma cross-validated unless the options fix them) and its direction.
void fit_svm_transfer(TransferVector& tv, const Eigen::MatrixXd& scaled, double scale, const OneVsRest& o,
                      const std::vector<int>& fold, int folds, const TransferOptions& options, const std::string& what) {
  const Eigen::Index n = scaled.rows(), dims = scaled.cols();
  SvmParams params;
  params.kernel = options.method == TransferMethod::SvmRbf ? SvmKernel::Rbf : SvmKernel::Linear;
  params.positive_weight = double(n - o.positives) / o.positives;  // balance one against six
  const std::vector<double> c_grid = options.C > 0 ? std::vector<double>{options.C} : kCGrid;
  std::vector<double> g_grid = {1.0};
  if (params.kernel == SvmKernel::Rbf) g_grid = options.gamma > 0 ? std::vector<double>{options.gamma} : kGammaGrid;
  const GridChoice best = grid_search(c_grid, g_grid, [&](double C, double g) {
    params.C = C;
    params.gamma = g / dims;
    return cross_validate(scaled, o.y, fold, folds, params);
  });
  tv.C = best.C;
  tv.gamma = best.gamma;
  tv.cv_balanced_accuracy = best.score;
  params.C = tv.C;
  params.gamma = tv.gamma / dims;
  tv.svm = train_svm(scaled, o.y, params);
  unscale_svm(tv.svm, scale);
  if (params.kernel == SvmKernel::Linear) {
    tv.direction = normalized(tv.svm.primal_weight(), what);
    tv.svm = SvmModel{};  // the direction is all a linear transfer needs
  } else {
    tv.away = normalized(o.mean_in - o.mean_out, what);
    const Eigen::VectorXd g = tv.svm.decision_gradient(tv.centroid);
    tv.direction = g.dot(tv.away) > 0 ? g.normalized() : tv.away;
  }
}

// One unit of q = the spread of the class along its own transfer direction.
double class_spread(const Eigen::Ref<const Eigen::MatrixXd>& features, const OneVsRest& o,
                    const Eigen::VectorXd& direction, double fallback) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < features.rows(); ++i)
    if (o.y[i] > 0) sum += std::pow((features.row(i).transpose() - o.mean_in).dot(direction), 2);
  const double delta = o.positives > 1 ? std::sqrt(sum / (o.positives - 1)) : 0.0;
  return delta > 0 ? delta : fallback;
}

}  // namespace

std::vector<TransferVector> fit_transfer_vectors(const Eigen::Ref<const Eigen::MatrixXd>& features,
                                                 const std::vector<int>& labels,
                                                 const std::vector<int>& subjects, int classes,
                                                 const TransferOptions& options,
                                                 const ProgressFn& progress) {
  const Eigen::Index n = features.rows();
  if (static_cast<Eigen::Index>(labels.size()) != n || static_cast<Eigen::Index>(subjects.size()) != n)
    throw Error("transfer vectors: labels and subjects must have one entry per sample");
  const int subject_count = static_cast<int>(std::set<int>(subjects.begin(), subjects.end()).size());
  const int folds = std::max(2, std::min(options.folds, subject_count));
  const std::vector<int> fold = subject_folds(subjects, folds);
  const double scale = feature_scale(features);
  const Eigen::MatrixXd scaled = features / scale;

  std::vector<TransferVector> result(classes);
  for (int c = 0; c < classes; ++c) {
    report(progress, double(c) / classes, "transfer vector " + std::to_string(c + 1) + "/" +
                                              std::to_string(classes));
    TransferVector& tv = result[c];
    tv.method = options.method;
    const OneVsRest o = one_vs_rest(features, labels, c);
    tv.centroid = o.mean_in;
    const std::string what = "class " + std::to_string(c);
    if (options.method == TransferMethod::Lda)
      tv.direction = lda_direction(features, o, what);
    else
      fit_svm_transfer(tv, scaled, scale, o, fold, folds, options, what);
    tv.delta = options.delta > 0 ? options.delta : class_spread(features, o, tv.direction, scale);
  }
  report(progress, 1.0, "transfer vectors done");
  return result;
}

}  // namespace hyojo

// One-vs-rest transfer vectors in PCA space: linear SVM, RBF SVM (a curved path along the
// decision gradient) and Fisher LDA, with C and gamma picked by subject-grouped cross-validation.
#include "hyojo/transfer.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "hyojo/error.hpp"

namespace hyojo {

const std::vector<double> kCGrid = {0.1, 1.0, 10.0, 100.0};
const std::vector<double> kGammaGrid = {0.25, 1.0, 4.0};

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
    std::vector<int> train, test;
    for (size_t i = 0; i < y.size(); ++i) (fold[i] == k ? test : train).push_back(static_cast<int>(i));
    std::vector<int> ytrain;
    for (int i : train) ytrain.push_back(y[i]);
    if (test.empty() || std::set<int>(ytrain.begin(), ytrain.end()).size() < 2) continue;
    const SvmModel m = train_svm(select_rows(x, train), ytrain, params);
    for (int i : test) {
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

bool grid_point_is_better(double accuracy, double C, double gamma, double best_accuracy, double best_C,
                          double best_gamma) {
  if (accuracy > best_accuracy + 1e-9) return true;
  if (accuracy < best_accuracy - 1e-9) return false;
  // Ties (common on small, well-separated databases) go to the middle of the grid: a very small
  // C gives flat decision values, whose Platt probabilities and gradients are unreliable.
  auto off_centre = [](double c, double g) { return std::abs(std::log10(c) - 1.0) + std::abs(std::log(g)); };
  return off_centre(C, gamma) < off_centre(best_C, best_gamma) - 1e-12;
}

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

std::vector<TransferVector> fit_transfer_vectors(const Eigen::Ref<const Eigen::MatrixXd>& features,
                                                 const std::vector<int>& labels,
                                                 const std::vector<int>& subjects, int classes,
                                                 const TransferOptions& options,
                                                 const ProgressFn& progress) {
  const Eigen::Index n = features.rows(), dims = features.cols();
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
    std::vector<int> y(n);
    int positives = 0;
    for (Eigen::Index i = 0; i < n; ++i) positives += (y[i] = labels[i] == c ? 1 : -1) > 0;
    if (positives == 0 || positives == n)
      throw Error("transfer vectors: class " + std::to_string(c) + " needs samples inside and outside it");
    Eigen::VectorXd mean_in = Eigen::VectorXd::Zero(dims), mean_out = Eigen::VectorXd::Zero(dims);
    for (Eigen::Index i = 0; i < n; ++i) (y[i] > 0 ? mean_in : mean_out) += features.row(i).transpose();
    mean_in /= positives;
    mean_out /= double(n - positives);
    tv.centroid = mean_in;
    const std::string what = "class " + std::to_string(c);

    if (options.method == TransferMethod::Lda) {
      Eigen::MatrixXd within = Eigen::MatrixXd::Zero(dims, dims);
      for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::VectorXd d = features.row(i).transpose() - (y[i] > 0 ? mean_in : mean_out);
        within += d * d.transpose();
      }
      // A small ridge keeps S_w invertible when components outnumber samples of a class.
      within.diagonal().array() += 1e-3 * within.trace() / dims + 1e-12;
      tv.direction = normalized(within.ldlt().solve(mean_in - mean_out), what);
    } else {
      SvmParams params;
      params.kernel = options.method == TransferMethod::SvmRbf ? SvmKernel::Rbf : SvmKernel::Linear;
      params.positive_weight = double(n - positives) / positives;  // balance one against six
      const std::vector<double> c_grid = options.C > 0 ? std::vector<double>{options.C} : kCGrid;
      std::vector<double> g_grid = {1.0};
      if (params.kernel == SvmKernel::Rbf)
        g_grid = options.gamma > 0 ? std::vector<double>{options.gamma} : kGammaGrid;
      double best = -1.0;
      for (double C : c_grid)
        for (double g : g_grid) {
          params.C = C;
          params.gamma = g / dims;
          const bool fixed = c_grid.size() == 1 && g_grid.size() == 1;
          const double acc = cross_validate(scaled, y, fold, folds, params);
          if (fixed || grid_point_is_better(acc, C, g, best, tv.C, tv.gamma)) {
            best = acc;
            tv.C = C;
            tv.gamma = g;
          }
        }
      tv.cv_balanced_accuracy = best;
      params.C = tv.C;
      params.gamma = tv.gamma / dims;
      tv.svm = train_svm(scaled, y, params);
      unscale_svm(tv.svm, scale);
      if (params.kernel == SvmKernel::Linear) {
        tv.direction = normalized(tv.svm.primal_weight(), what);
        tv.svm = SvmModel{};  // the direction is all a linear transfer needs
      } else {
        tv.away = normalized(mean_in - mean_out, what);
        const Eigen::VectorXd g = tv.svm.decision_gradient(tv.centroid);
        tv.direction = g.dot(tv.away) > 0 ? g.normalized() : tv.away;
      }
    }
    if (options.delta > 0) {
      tv.delta = options.delta;
    } else {
      // One unit of q = the spread of the class along its own transfer direction.
      double sum = 0.0;
      for (Eigen::Index i = 0; i < n; ++i)
        if (y[i] > 0) sum += std::pow((features.row(i).transpose() - mean_in).dot(tv.direction), 2);
      tv.delta = positives > 1 ? std::sqrt(sum / (positives - 1)) : 0.0;
      if (!(tv.delta > 0)) tv.delta = scale;
    }
  }
  report(progress, 1.0, "transfer vectors done");
  return result;
}

}  // namespace hyojo

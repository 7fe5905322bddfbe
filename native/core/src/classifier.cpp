// Multiclass SVM classifier with C and gamma chosen by subject-grouped cross-validation.
#include "hyojo/classifier.hpp"

#include <algorithm>
#include <set>

#include "hyojo/error.hpp"
#include "hyojo/transfer.hpp"

namespace hyojo {

Eigen::VectorXd ExpressionClassifier::probabilities(const Eigen::Ref<const Eigen::VectorXd>& features) const {
  if (svm.empty()) throw Error("the model has no classifier");
  const Eigen::VectorXd p = svm.probabilities(features);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(classes);
  for (size_t i = 0; i < svm.labels.size(); ++i) out[svm.labels[i]] = p[i];
  return out;
}

ExpressionClassifier fit_classifier(const Eigen::Ref<const Eigen::MatrixXd>& features,
                                    const std::vector<int>& labels, const std::vector<int>& subjects,
                                    int classes, int folds) {
  const Eigen::Index n = features.rows(), dims = features.cols();
  const int subject_count = static_cast<int>(std::set<int>(subjects.begin(), subjects.end()).size());
  folds = std::max(2, std::min(folds, subject_count));
  const std::vector<int> fold = subject_folds(subjects, folds);
  const double scale = feature_scale(features);
  const Eigen::MatrixXd scaled = features / scale;

  ExpressionClassifier result;
  result.classes = classes;
  SvmParams params;
  params.kernel = SvmKernel::Rbf;
  double best = -1.0;
  for (double C : kCGrid)
    for (double g : kGammaGrid) {
      params.C = C;
      params.gamma = g / dims;
      int correct = 0, total = 0;
      for (int k = 0; k < folds; ++k) {
        std::vector<int> train, test, ytrain;
        for (Eigen::Index i = 0; i < n; ++i) (fold[i] == k ? test : train).push_back(static_cast<int>(i));
        for (int i : train) ytrain.push_back(labels[i]);
        if (test.empty() || std::set<int>(ytrain.begin(), ytrain.end()).size() < 2) continue;
        Eigen::MatrixXd xtrain(train.size(), dims);
        for (size_t i = 0; i < train.size(); ++i) xtrain.row(i) = scaled.row(train[i]);
        const SvmModel m = train_svm(xtrain, ytrain, params);
        for (int i : test) {
          correct += m.predict(scaled.row(i).transpose()) == labels[i];
          ++total;
        }
      }
      const double acc = total ? double(correct) / total : 0.0;
      if (grid_point_is_better(acc, C, g, best, result.C, result.gamma)) {
        best = acc;
        result.C = C;
        result.gamma = g;
      }
    }
  result.cv_accuracy = best;
  params.C = result.C;
  params.gamma = result.gamma / dims;
  params.probability = true;
  result.svm = train_svm(scaled, labels, params);
  unscale_svm(result.svm, scale);
  return result;
}

}  // namespace hyojo

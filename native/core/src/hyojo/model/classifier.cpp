// Multiclass SVM classifier with C and gamma chosen by subject-grouped cross-validation.
#include "hyojo/model/classifier.hpp"

#include <algorithm>
#include <set>

#include "hyojo/error.hpp"
#include "hyojo/model/grid_search.hpp"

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
  const Eigen::Index dims = features.cols();
  const int subject_count = static_cast<int>(std::set<int>(subjects.begin(), subjects.end()).size());
  folds = std::max(2, std::min(folds, subject_count));
  const std::vector<int> fold = subject_folds(subjects, folds);
  const double scale = feature_scale(features);
  const Eigen::MatrixXd scaled = features / scale;

  ExpressionClassifier result;
  result.classes = classes;
  SvmParams params;
  params.kernel = SvmKernel::Rbf;
  const GridChoice best = grid_search(kCGrid, kGammaGrid, [&](double C, double g) {
    params.C = C;
    params.gamma = g / dims;
    int correct = 0, total = 0;
    for (int k = 0; k < folds; ++k) {
      const FoldSplit split = fold_split(fold, k, labels);
      if (!split.usable()) continue;
      Eigen::MatrixXd xtrain(split.train.size(), dims);
      for (size_t i = 0; i < split.train.size(); ++i) xtrain.row(i) = scaled.row(split.train[i]);
      const SvmModel m = train_svm(xtrain, split.train_labels, params);
      for (int i : split.test) {
        correct += m.predict(scaled.row(i).transpose()) == labels[i];
        ++total;
      }
    }
    return total ? double(correct) / total : 0.0;
  });
  result.C = best.C;
  result.gamma = best.gamma;
  result.cv_accuracy = best.score;
  params.C = result.C;
  params.gamma = result.gamma / dims;
  params.probability = true;
  result.svm = train_svm(scaled, labels, params);
  unscale_svm(result.svm, scale);
  return result;
}

}  // namespace hyojo

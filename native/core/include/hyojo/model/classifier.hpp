// Expression classifier over displacements in PCA space: a multiclass RBF SVM with probabilities.
#pragma once
#include <vector>

#include "hyojo/model/svm.hpp"

namespace hyojo {

struct ExpressionClassifier {
  SvmModel svm;          // labels are class indices 0..classes-1
  double C = 0.0, gamma = 0.0;
  double cv_accuracy = -1.0;  // subject-grouped cross-validated accuracy
  int classes = 0;

  // Probability of each class 0..classes-1 (in class order, not libsvm's label order).
  Eigen::VectorXd probabilities(const Eigen::Ref<const Eigen::VectorXd>& features) const;
};

ExpressionClassifier fit_classifier(const Eigen::Ref<const Eigen::MatrixXd>& features,
                                    const std::vector<int>& labels, const std::vector<int>& subjects,
                                    int classes, int folds);

}  // namespace hyojo

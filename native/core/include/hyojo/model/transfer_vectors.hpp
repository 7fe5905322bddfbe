// Impression transfer vectors (paper eq. 2): for each expression, a direction in PCA space that
// leads away from the other expressions, found one-vs-rest by an SVM (linear or RBF) or Fisher LDA.
#pragma once
#include <string>
#include <vector>

#include "hyojo/model/svm.hpp"
#include "hyojo/types.hpp"

namespace hyojo {

enum class TransferMethod { SvmRbf, SvmLinear, Lda };

TransferMethod transfer_method_from_name(const std::string& name);  // "rbf" | "linear" | "lda"
std::string transfer_method_name(TransferMethod method);

struct TransferOptions {
  TransferMethod method = TransferMethod::SvmRbf;
  double C = 0.0;      // > 0: fixed; else chosen by subject-grouped cross-validation
  double gamma = 0.0;  // RBF, in units of 1/(K * feature variance); > 0 fixed, else cross-validated
  double delta = 0.0;  // > 0: step length in PCA units; else the class's spread along w
  int folds = 5;       // cross-validation folds (capped at the number of subjects)
};

struct TransferVector {
  TransferMethod method = TransferMethod::SvmRbf;
  Eigen::VectorXd centroid;   // f-bar: the class mean in PCA space
  Eigen::VectorXd direction;  // unit w (for RBF: the normalised gradient at the centroid)
  double delta = 0.0;         // PCA-space length of one unit of strength q
  SvmModel svm;               // RBF: the decision function whose gradient the path follows
  Eigen::VectorXd away;       // RBF: unit vector from the other classes' mean to this class's
  double C = 0.0, gamma = 0.0;
  double cv_balanced_accuracy = -1.0;  // SVM only; -1 when not measured

  // The PCA-space offset from the centroid after moving q * delta along the transfer field:
  // a straight line for linear SVM and LDA, a curve following the decision gradient for RBF.
  Eigen::VectorXd offset(double q) const;
};

// features: n x K PCA coefficients; labels: class 0..classes-1 per row; subjects: subject per row.
std::vector<TransferVector> fit_transfer_vectors(const Eigen::Ref<const Eigen::MatrixXd>& features,
                                                 const std::vector<int>& labels,
                                                 const std::vector<int>& subjects, int classes,
                                                 const TransferOptions& options,
                                                 const ProgressFn& progress = {});

}  // namespace hyojo

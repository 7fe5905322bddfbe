// A thin, value-type wrapper around libsvm: train, then keep the trained model as plain arrays
// (so the model file can store it without libsvm's text format) and predict from them.
#pragma once
#include <string>
#include <vector>

#include "hyojo/types.hpp"

namespace hyojo {

enum class SvmKernel { Linear = 0, Rbf = 2 };  // libsvm's codes

struct SvmParams {
  SvmKernel kernel = SvmKernel::Rbf;
  double C = 1.0;
  double gamma = 1.0;
  bool probability = false;
  double positive_weight = 1.0;  // binary only: C multiplier for label +1 (class balance)
};

struct SvmModel {
  SvmKernel kernel = SvmKernel::Rbf;
  double gamma = 0.0;
  std::vector<int> labels;            // class labels, libsvm's order
  std::vector<int> class_sv_counts;   // support vectors per class
  Eigen::MatrixXd support_vectors;    // l x dims
  Eigen::MatrixXd coefficients;       // (classes-1) x l
  std::vector<double> rho;            // one per class pair
  std::vector<double> prob_a, prob_b; // Platt scaling per pair, empty without probability

  bool empty() const { return labels.empty(); }
  // Binary models (labels {+1, -1}): the decision value, positive on the +1 side.
  double decision(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // Its gradient with respect to x.
  Eigen::VectorXd decision_gradient(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // Linear binary models: the primal weight vector w with decision = w.x - rho.
  Eigen::VectorXd primal_weight() const;
  // Multiclass: the predicted label.
  int predict(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // Multiclass with probability: P(label) in the order of `labels`.
  Eigen::VectorXd probabilities(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

// Checks a model read from outside (a file) before libsvm sees it: kernel, finite numbers, and
// every array's length against the class and support-vector counts and `dims`. Throws
// hyojo::Error starting with `what` (the file and field) and naming the part at fault.
void check_svm(const SvmModel& model, Eigen::Index dims, const std::string& what);

// Trains on the rows of x. Binary problems use labels +1/-1 and come back with labels {+1, -1}
// so that a positive decision value always means the +1 class. Deterministic.
SvmModel train_svm(const Eigen::Ref<const Eigen::MatrixXd>& x, const std::vector<int>& y,
                   const SvmParams& params);

// Features are divided by one global scale (their RMS spread about the mean) before libsvm sees
// them, and the trained model is mapped back so it works on raw features.
double feature_scale(const Eigen::Ref<const Eigen::MatrixXd>& features);
void unscale_svm(SvmModel& model, double scale);

}  // namespace hyojo

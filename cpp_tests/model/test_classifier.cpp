// The expression classifier: cross-validated C and gamma, probabilities in class order.
#include <gtest/gtest.h>

#include <random>

#include "hyojo/model/classifier.hpp"
#include "hyojo/model/grid_search.hpp"

using namespace hyojo;

namespace {

// `subjects` subjects, each showing `classes` classes around fixed centres in 4D.
void clusters(int subjects, int classes, double spread, Eigen::MatrixXd& x, std::vector<int>& labels,
              std::vector<int>& subject_of, Eigen::MatrixXd& centres) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  centres = Eigen::MatrixXd::Zero(classes, 4);
  for (int c = 0; c < classes; ++c) centres(c, c % 4) = 3.0 * (c < 4 ? 1 : -1);
  x.resize(subjects * classes, 4);
  labels.clear();
  subject_of.clear();
  for (int s = 0; s < subjects; ++s)
    for (int c = classes - 1; c >= 0; --c) {  // reversed, so libsvm's label order is not the class order
      const Eigen::Index row = static_cast<Eigen::Index>(labels.size());
      for (int d = 0; d < 4; ++d) x(row, d) = centres(c, d) + spread * normal(rng);
      labels.push_back(c);
      subject_of.push_back(s);
    }
}

}  // namespace

TEST(Classifier, SeparableClassesAreRecognisedWithProbabilitiesInClassOrder) {
  Eigen::MatrixXd x, centres;
  std::vector<int> labels, subjects;
  clusters(8, 5, 0.3, x, labels, subjects, centres);
  const ExpressionClassifier k = fit_classifier(x, labels, subjects, 5, 4);
  EXPECT_EQ(k.classes, 5);
  EXPECT_GT(k.cv_accuracy, 0.95);
  EXPECT_NE(std::find(kCGrid.begin(), kCGrid.end(), k.C), kCGrid.end());
  EXPECT_NE(std::find(kGammaGrid.begin(), kGammaGrid.end(), k.gamma), kGammaGrid.end());
  for (int c = 0; c < 5; ++c) {
    const Eigen::VectorXd p = k.probabilities(centres.row(c).transpose());
    ASSERT_EQ(p.size(), 5);
    EXPECT_NEAR(p.sum(), 1.0, 1e-9);
    Eigen::Index best = 0;
    p.maxCoeff(&best);
    EXPECT_EQ(best, c);
    EXPECT_GT(p[c], 0.5);
  }
}

TEST(Classifier, OverlappingClassesScoreLowerInCrossValidation) {
  Eigen::MatrixXd x, centres;
  std::vector<int> labels, subjects;
  clusters(8, 5, 0.3, x, labels, subjects, centres);
  const double clear = fit_classifier(x, labels, subjects, 5, 4).cv_accuracy;
  clusters(8, 5, 4.0, x, labels, subjects, centres);
  const double blurred = fit_classifier(x, labels, subjects, 5, 4).cv_accuracy;
  EXPECT_LT(blurred, clear - 0.2) << blurred << " vs " << clear;
}

TEST(Classifier, AModelWithoutAClassifierSaysSo) {
  const ExpressionClassifier empty;
  EXPECT_ANY_THROW(empty.probabilities(Eigen::VectorXd::Zero(3)));
}

// Choosing the SVM's C and gamma: subject-grouped cross-validation folds and one grid search,
// shared by the transfer vectors and the classifier.
#pragma once
#include <functional>
#include <vector>

namespace hyojo {

extern const std::vector<double> kCGrid;      // cross-validation grid for C
extern const std::vector<double> kGammaGrid;  // ... and for gamma, times 1/K on scaled features

// Folds that keep each subject's samples together: fold index per sample, `folds` folds, the
// subjects dealt round in the order they first appear.
std::vector<int> subject_folds(const std::vector<int>& subjects, int folds);

// The rows of one fold: the fold's own rows are tested on a model trained on all the others.
struct FoldSplit {
  std::vector<int> train, test, train_labels;
  // A fold can be scored when it tests something and its training rows hold two labels or more.
  bool usable() const;
};
FoldSplit fold_split(const std::vector<int>& fold, int k, const std::vector<int>& labels);

// Higher accuracy wins; ties (within 1e-9) go to the centre of the grid.
bool grid_point_is_better(double accuracy, double C, double gamma, double best_accuracy, double best_C,
                          double best_gamma);

struct GridChoice {
  double C = 0.0, gamma = 0.0;
  double score = -1.0;  // the chosen point's score
};

// Scores every (C, gamma) of the grids (C outer) and keeps the best by grid_point_is_better.
GridChoice grid_search(const std::vector<double>& c_grid, const std::vector<double>& gamma_grid,
                       const std::function<double(double C, double gamma)>& score);

}  // namespace hyojo

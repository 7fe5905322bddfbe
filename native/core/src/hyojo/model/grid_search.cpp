// Cross-validation folds and the (C, gamma) grid search.
#include "hyojo/model/grid_search.hpp"

#include <cmath>
#include <map>
#include <set>

namespace hyojo {

const std::vector<double> kCGrid = {0.1, 1.0, 10.0, 100.0};
const std::vector<double> kGammaGrid = {0.25, 1.0, 4.0};

std::vector<int> subject_folds(const std::vector<int>& subjects, int folds) {
  std::map<int, int> order;  // subject -> rank in first-seen order
  for (int s : subjects) order.emplace(s, static_cast<int>(order.size()));
  std::vector<int> fold(subjects.size());
  for (size_t i = 0; i < subjects.size(); ++i) fold[i] = order[subjects[i]] % folds;
  return fold;
}

bool FoldSplit::usable() const {
  return !test.empty() && std::set<int>(train_labels.begin(), train_labels.end()).size() >= 2;
}

FoldSplit fold_split(const std::vector<int>& fold, int k, const std::vector<int>& labels) {
  FoldSplit s;
  for (size_t i = 0; i < fold.size(); ++i) (fold[i] == k ? s.test : s.train).push_back(static_cast<int>(i));
  for (int i : s.train) s.train_labels.push_back(labels[i]);
  return s;
}

bool grid_point_is_better(double accuracy, double C, double gamma, double best_accuracy, double best_C,
                          double best_gamma) {
  if (accuracy > best_accuracy + 1e-9) return true;
  if (accuracy < best_accuracy - 1e-9) return false;
  // Ties (common on small, well-separated databases) go to the middle of the grid: a very small
  // C gives flat decision values, whose Platt probabilities and gradients are unreliable.
  auto off_centre = [](double c, double g) { return std::abs(std::log10(c) - 1.0) + std::abs(std::log(g)); };
  return off_centre(C, gamma) < off_centre(best_C, best_gamma) - 1e-12;
}

GridChoice grid_search(const std::vector<double>& c_grid, const std::vector<double>& gamma_grid,
                       const std::function<double(double C, double gamma)>& score) {
  GridChoice best;
  for (double C : c_grid)
    for (double g : gamma_grid) {
      const double s = score(C, g);
      if (grid_point_is_better(s, C, g, best.score, best.C, best.gamma)) best = {C, g, s};
    }
  return best;
}

}  // namespace hyojo

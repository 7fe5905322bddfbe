// Cross-validation folds and the (C, gamma) grid search.
#include <gtest/gtest.h>

#include <set>

#include "hyojo/model/grid_search.hpp"

using namespace hyojo;

TEST(GridSearch, SubjectFoldsKeepEachSubjectTogether) {
  const std::vector<int> subjects = {4, 4, 9, 9, 9, 1, 1, 4, 7};
  const std::vector<int> fold = subject_folds(subjects, 3);
  ASSERT_EQ(fold.size(), subjects.size());
  for (size_t i = 0; i < subjects.size(); ++i)
    for (size_t j = 0; j < subjects.size(); ++j)
      if (subjects[i] == subjects[j]) EXPECT_EQ(fold[i], fold[j]);
  // Dealt round in first-seen order: 4 -> 0, 9 -> 1, 1 -> 2, 7 -> 0.
  EXPECT_EQ(fold[0], 0);
  EXPECT_EQ(fold[2], 1);
  EXPECT_EQ(fold[5], 2);
  EXPECT_EQ(fold[8], 0);
}

TEST(GridSearch, FoldSplitTestsTheFoldOnTheRest) {
  const std::vector<int> fold = {0, 1, 0, 1, 2};
  const std::vector<int> labels = {5, 5, 6, 6, 5};
  const FoldSplit s = fold_split(fold, 1, labels);
  EXPECT_EQ(s.test, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.train, (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(s.train_labels, (std::vector<int>{5, 6, 5}));
  EXPECT_TRUE(s.usable());
  EXPECT_FALSE(fold_split(fold, 3, labels).usable());            // tests nothing
  EXPECT_FALSE(fold_split({0, 0, 1}, 1, {2, 2, 3}).usable());     // trains on one label only
}

TEST(GridSearch, TakesTheBestScoreAndBreaksTiesTowardsTheCentre) {
  std::set<std::pair<double, double>> seen;
  const GridChoice peak = grid_search(kCGrid, kGammaGrid, [&](double C, double g) {
    seen.insert({C, g});
    return C == 100.0 && g == 0.25 ? 0.9 : 0.5;
  });
  EXPECT_EQ(seen.size(), kCGrid.size() * kGammaGrid.size());
  EXPECT_EQ(peak.C, 100.0);
  EXPECT_EQ(peak.gamma, 0.25);
  EXPECT_EQ(peak.score, 0.9);
  // Everything ties: the centre of the grid (C = 10, gamma = 1) wins, not the first point.
  const GridChoice flat = grid_search(kCGrid, kGammaGrid, [](double, double) { return 0.7; });
  EXPECT_EQ(flat.C, 10.0);
  EXPECT_EQ(flat.gamma, 1.0);
  // A one-point grid returns that point whatever its score.
  const GridChoice fixed = grid_search({3.0}, {2.0}, [](double, double) { return 0.0; });
  EXPECT_EQ(fixed.C, 3.0);
  EXPECT_EQ(fixed.score, 0.0);
}

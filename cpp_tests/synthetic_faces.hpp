// Small synthetic databases for the C++ tests: each expression is a fixed displacement pattern,
// scaled per subject and with noise, on top of a random neutral.
#pragma once
#include <random>

#include "hyojo/model/model.hpp"

namespace hyojo::test_data {

struct SyntheticDb {
  RowMatrixXf expressions, neutrals;
  std::vector<int> subject_of, expression_of;
  std::vector<std::string> names;
  RowMatrixXf patterns;  // 7 x 3V
  TrainingSet training() const { return {expressions, neutrals, subject_of, expression_of, names}; }
};

inline SyntheticDb make_synthetic_db(int subjects, int vertices, unsigned seed = 7, float noise = 0.05f) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.f, 1.f);
  const int dims = 3 * vertices;
  SyntheticDb db;
  db.patterns.resize(7, dims);
  for (int e = 0; e < 7; ++e)
    for (int j = 0; j < dims; ++j) db.patterns(e, j) = normal(rng);
  db.neutrals.resize(subjects, dims);
  db.expressions.resize(subjects * 7, dims);
  for (int s = 0; s < subjects; ++s) {
    for (int j = 0; j < dims; ++j) db.neutrals(s, j) = 10.f * normal(rng);
    db.names.push_back("s" + std::to_string(s));
    const float gain = 1.f + 0.2f * normal(rng);
    for (int e = 0; e < 7; ++e) {
      const int row = s * 7 + e;
      for (int j = 0; j < dims; ++j)
        db.expressions(row, j) = db.neutrals(s, j) + gain * db.patterns(e, j) + noise * normal(rng);
      db.subject_of.push_back(s);
      db.expression_of.push_back(e);
    }
  }
  return db;
}

}  // namespace hyojo::test_data

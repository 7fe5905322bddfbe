// The paper's expression names and their indices.
#include <gtest/gtest.h>

#include "hyojo/model/expressions.hpp"

using namespace hyojo;

TEST(Expressions, NeutralFirstThenTheSevenLearnt) {
  EXPECT_EQ(expression_index("neutral"), 0);
  EXPECT_EQ(expression_index("a"), 1);
  EXPECT_EQ(expression_index("smile_open"), 7);
  EXPECT_EQ(expression_index("laugh"), -1);
  EXPECT_EQ(expression_index("A"), -1);  // names are exact
  for (size_t i = 0; i < kAllExpressions.size(); ++i) EXPECT_EQ(expression_index(kAllExpressions[i]), int(i));
}

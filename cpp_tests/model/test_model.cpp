// The model: built from a database, it generates each expression near its pattern, classifies
// it, runs sequences from neutral, and rejects databases it cannot learn from.
#include <gtest/gtest.h>

#include <limits>

#include "hyojo/error.hpp"
#include "hyojo/model/model.hpp"
#include "synthetic_faces.hpp"

using namespace hyojo;

namespace {

const Model& shared_model() {
  static const Model model = [] {
    const auto db = test_data::make_synthetic_db(8, 60);
    BuildOptions options;
    options.transfer.method = TransferMethod::SvmRbf;
    return build_model(db.training(), options);
  }();
  return model;
}

}  // namespace

TEST(Model, GeneratesEachExpressionNearItsPatternAndClassifiesIt) {
  const auto db = test_data::make_synthetic_db(8, 60);
  const Model& m = shared_model();
  ASSERT_EQ(m.expressions.size(), 7u);
  for (int e = 0; e < 7; ++e) {
    const Eigen::VectorXf d = m.target_displacement(m.expressions[e], 0.0);
    // q = 0 is the class mean: close to the pattern (gain ~1 on average).
    const float cosine = d.normalized().dot(db.patterns.row(e).transpose().normalized());
    EXPECT_GT(cosine, 0.95f) << m.expressions[e];
    const Eigen::VectorXd p = m.classify(m.target_displacement(m.expressions[e], 1.0));
    Eigen::Index best;
    p.maxCoeff(&best);
    EXPECT_EQ(best, e) << m.expressions[e];
    EXPECT_NEAR(p.sum(), 1.0, 1e-6);
  }
}

TEST(Model, SequenceStartsAtNeutralAndEndsAtTarget) {
  const Model& m = shared_model();
  const Eigen::VectorXf neutral = Eigen::VectorXf::LinSpaced(3 * m.vertex_count, -5.f, 5.f);
  const RowMatrixXf frames = m.sequence(neutral, "a", 1.5, 10, Easing::Sigmoid, 10.0);
  ASSERT_EQ(frames.rows(), 11);
  EXPECT_EQ((frames.row(0).transpose() - neutral).cwiseAbs().maxCoeff(), 0.f);
  const Eigen::VectorXf target = neutral + m.target_displacement("a", 1.5);
  EXPECT_LT((frames.row(10).transpose() - target).cwiseAbs().maxCoeff(), 1e-4f);
  const RowMatrixXf t = m.transition(neutral, "a", 1.0, "i", 1.0, 6, Easing::Linear, 10.0);
  EXPECT_LT((t.row(0).transpose() - neutral - m.target_displacement("a", 1.0)).norm(), 1e-4f);
  EXPECT_LT((t.row(6).transpose() - neutral - m.target_displacement("i", 1.0)).norm(), 1e-4f);
  EXPECT_THROW(m.sequence(neutral.head(9), "a", 1.0, 10, Easing::Linear, 1.0), Error);
  EXPECT_THROW(m.target_displacement("laugh", 1.0), Error);
}

TEST(ModelBuild, RejectsBadDatabases) {
  auto db = test_data::make_synthetic_db(3, 20);
  {  // one subject
    std::vector<int> rows = {0, 1, 2, 3, 4, 5, 6};
    RowMatrixXf ex = db.expressions.topRows(7);
    TrainingSet t{ex, db.neutrals, {0, 0, 0, 0, 0, 0, 0}, {0, 1, 2, 3, 4, 5, 6}, db.names};
    EXPECT_THROW(build_model(t, {}), Error);
  }
  {  // duplicate expression for one subject
    auto expression_of = db.expression_of;
    expression_of[1] = 0;
    TrainingSet t{db.expressions, db.neutrals, db.subject_of, expression_of, db.names};
    try {
      build_model(t, {});
      FAIL() << "no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("s0"), std::string::npos) << e.what();
    }
  }
  {  // NaN in an expression names the subject
    RowMatrixXf ex = db.expressions;
    ex(9, 4) = std::numeric_limits<float>::quiet_NaN();
    TrainingSet t{ex, db.neutrals, db.subject_of, db.expression_of, db.names};
    try {
      build_model(t, {});
      FAIL() << "no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("s1"), std::string::npos) << e.what();
    }
  }
}

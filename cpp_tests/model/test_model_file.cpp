// Model build and the .hyojo file: round trip, and damaged, truncated or future files rejected.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "hyojo/error.hpp"
#include "hyojo/model/model_file.hpp"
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

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temp_path(const std::string& name) { return std::string(HYOJO_TEST_TMPDIR) + "/" + name; }

std::string error_of(const std::string& bytes) {
  try {
    load_model_bytes(bytes, "test.hyojo");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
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

TEST(ModelFile, RoundTripKeepsEverything) {
  const Model& m = shared_model();
  const std::string path = temp_path("roundtrip.hyojo");
  save_model(path, m);
  const Model back = load_model(path);
  EXPECT_EQ(back.vertex_count, m.vertex_count);
  EXPECT_EQ(back.expressions, m.expressions);
  EXPECT_EQ(back.subjects, m.subjects);
  EXPECT_EQ(back.method, m.method);
  for (const auto& e : m.expressions) {
    EXPECT_EQ((back.target_displacement(e, 1.3) - m.target_displacement(e, 1.3)).cwiseAbs().maxCoeff(), 0.f) << e;
    EXPECT_EQ((back.classify(m.target_displacement(e, 1.0)) - m.classify(m.target_displacement(e, 1.0))).norm(), 0.0);
  }
  std::remove(path.c_str());
}

TEST(ModelFile, RejectsDamagedTruncatedAndFutureFiles) {
  const std::string path = temp_path("damaged.hyojo");
  save_model(path, shared_model());
  const std::string good = read_all(path);
  std::remove(path.c_str());
  ASSERT_EQ(error_of(good), "");

  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  EXPECT_NE(error_of(flipped).find("checksum"), std::string::npos) << error_of(flipped);

  EXPECT_NE(error_of(good.substr(0, good.size() - 100)).find("truncated"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, 12)).find("truncated"), std::string::npos);

  std::string future = good;
  future[8] = 99;  // format version field
  EXPECT_NE(error_of(future).find("newer"), std::string::npos) << error_of(future);

  EXPECT_NE(error_of("# just some text file\n").find("not a Hyojo model"), std::string::npos);
  EXPECT_THROW(load_model(temp_path("does-not-exist.hyojo")), Error);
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

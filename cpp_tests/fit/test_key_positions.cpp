// An expression key's positions in one call: the same as the model's displacement, framed and
// carried across the binding, added to the basis; wrong shapes are errors naming what to redo.
#include <gtest/gtest.h>

#include "hyojo/error.hpp"
#include "hyojo/fit/face_fit.hpp"
#include "hyojo/fit/key_positions.hpp"
#include "synthetic_faces.hpp"

using namespace hyojo;

namespace {

Eigen::Matrix3f some_frame() {
  Eigen::Matrix3f frame;
  frame << 0.f, 0.f, 10.f, 10.f, 0.f, 0.f, 0.f, 10.f, 0.f;  // a Y-up <-> Z-up swap in other units
  return frame;
}

RowMatrixX3f some_basis(Eigen::Index n) {
  RowMatrixX3f basis(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) basis.row(i) << float(i), 2.f * float(i), -float(i);
  return basis;
}

}  // namespace

TEST(KeyPositions, TemplateTopologyIsBasisPlusFramedDisplacement) {
  const Model& m = test_data::shared_model();
  const RowMatrixX3f basis = some_basis(m.vertex_count);
  const Eigen::Matrix3f frame = some_frame();
  Eigen::VectorXf scratch(3 * m.vertex_count);
  for (double q : {0.0, 1.0, 2.5}) {
    RowMatrixX3f out(m.vertex_count, 3);
    expression_key_positions(m, "a", q, frame, RowMatrixXi(0, 3), RowMatrixX3f(0, 3), Eigen::VectorXf(0), basis, scratch, out);
    const Eigen::VectorXf d = m.target_displacement("a", q);
    const RowMatrixX3f expected = basis + Eigen::Map<const RowMatrixX3f>(d.data(), m.vertex_count, 3) * frame.transpose();
    EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-4f) << q;
  }
  RowMatrixX3f out = basis;  // "neutral" leaves the basis, in place too
  expression_key_positions(m, "neutral", 1.0, frame, RowMatrixXi(0, 3), RowMatrixX3f(0, 3), Eigen::VectorXf(0), out,
                           scratch, out);
  EXPECT_EQ((out - basis).cwiseAbs().maxCoeff(), 0.f);
}

TEST(KeyPositions, BoundFaceMatchesApplyBinding) {
  const Model& m = test_data::shared_model();
  const Eigen::Index n = 25;
  SurfaceBinding binding;
  binding.vertices.resize(n, 3);
  binding.weights.resize(n, 3);
  Eigen::VectorXf falloff(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    binding.vertices.row(i) << int(i % m.vertex_count), int((3 * i + 1) % m.vertex_count), int((7 * i + 2) % m.vertex_count);
    binding.weights.row(i) << 0.2f, 0.3f, 0.5f;
    falloff[i] = float(i) / float(n - 1);
  }
  const RowMatrixX3f basis = some_basis(n);
  const Eigen::Matrix3f frame = some_frame();
  RowMatrixX3f out(n, 3);
  Eigen::VectorXf scratch(3 * m.vertex_count);
  expression_key_positions(m, "o", 1.7, frame, binding.vertices, binding.weights, falloff, basis, scratch, out);
  const Eigen::VectorXf d = m.target_displacement("o", 1.7);
  const RowMatrixX3f framed = Eigen::Map<const RowMatrixX3f>(d.data(), m.vertex_count, 3) * frame.transpose();
  RowMatrixX3f carried(n, 3);
  apply_binding(binding, falloff, framed, carried);
  EXPECT_LT((out - basis - carried).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST(KeyPositions, RejectsMismatchedShapes) {
  const Model& m = test_data::shared_model();
  const Eigen::Matrix3f frame = Eigen::Matrix3f::Identity();
  const RowMatrixX3f basis = some_basis(m.vertex_count + 1);
  RowMatrixX3f out(m.vertex_count + 1, 3);
  const RowMatrixXi none(0, 3);
  const RowMatrixX3f no_weights(0, 3);
  Eigen::VectorXf scratch(3 * m.vertex_count);
  EXPECT_THROW(expression_key_positions(m, "a", 1.0, frame, none, no_weights, Eigen::VectorXf(0), basis, scratch, out),
               Error);
  RowMatrixXi outside = RowMatrixXi::Constant(m.vertex_count + 1, 3, m.vertex_count);
  const RowMatrixX3f weights = RowMatrixX3f::Constant(m.vertex_count + 1, 3, 1.f / 3.f);
  const Eigen::VectorXf falloff = Eigen::VectorXf::Ones(m.vertex_count + 1);
  EXPECT_THROW(expression_key_positions(m, "a", 1.0, frame, outside, weights, falloff, basis, scratch, out), Error);
  RowMatrixX3f template_out(m.vertex_count, 3);
  EXPECT_THROW(expression_key_positions(m, "laugh", 1.0, frame, none, no_weights, Eigen::VectorXf(0),
                                        some_basis(m.vertex_count), scratch, template_out),
               Error);
  Eigen::VectorXf short_scratch(3);
  EXPECT_THROW(expression_key_positions(m, "a", 1.0, frame, none, no_weights, Eigen::VectorXf(0),
                                        some_basis(m.vertex_count), short_scratch, template_out),
               Error);
}

TEST(KeyPositions, FaceSpaceRowsGiveTheCarriedKeys) {
  // The rows carried once and combined per strength: the same keys as carrying D each time.
  const Model& m = test_data::shared_model();
  const Eigen::Index n = 40;
  RowMatrixXi vertices(n, 3);
  RowMatrixX3f weights(n, 3);
  Eigen::VectorXf falloff(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    vertices.row(i) << int(i % m.vertex_count), int((5 * i + 1) % m.vertex_count), int((11 * i + 3) % m.vertex_count);
    weights.row(i) << 0.6f, 0.1f, 0.3f;
    falloff[i] = 1.f - float(i) / float(n);
  }
  const RowMatrixX3f basis = some_basis(n);
  const Eigen::Matrix3f frame = some_frame();
  const RowMatrixXf rows = carried_model_rows(m, frame, n, vertices, weights, falloff);
  ASSERT_EQ(rows.rows(), m.pca.basis.rows() + 1);
  Eigen::VectorXf scratch(3 * m.vertex_count);
  for (double q : {-0.5, 1.0, 2.5}) {
    RowMatrixX3f carried(n, 3), from_rows(n, 3);
    expression_key_positions(m, "e", q, frame, vertices, weights, falloff, basis, scratch, carried);
    face_space_key_positions(m, "e", q, rows, basis, from_rows);
    EXPECT_LT((from_rows - carried).cwiseAbs().maxCoeff(), 1e-3f) << q;
  }
  RowMatrixX3f out = basis;  // "neutral" leaves the basis, in place too
  face_space_key_positions(m, "neutral", 1.0, rows, out, out);
  EXPECT_EQ((out - basis).cwiseAbs().maxCoeff(), 0.f);
  RowMatrixX3f short_out(n - 1, 3);
  EXPECT_THROW(face_space_key_positions(m, "e", 1.0, rows, basis, short_out), Error);
  EXPECT_THROW(face_space_key_positions(m, "e", 1.0, rows.topRows(1), basis, out), Error);
}

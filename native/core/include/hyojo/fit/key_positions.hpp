// An expression's shape-key positions on a face in one call: the live strength slider's path.
#pragma once
#include <string>

#include "hyojo/model/model.hpp"

namespace hyojo {

// out = basis + carry(D(expression, q)), where carry turns the model-frame displacement into the
// face's coordinates with `frame` (3 x 3) and, for a face bound to the template's surface, moves
// it across the binding: face vertex i takes falloff(i) * sum_b bound_weights(i, b) *
// D(bound_vertices(i, b)). A face in the template's own topology passes 0 bound rows.
// One pass over the K basis rows into `scratch` (3V floats: the caller's, so a slider move
// allocates nothing here; no BLAS call, whose threads wake slowly on a busy machine), framed there,
// and one over the face; `out` may be `basis` itself.
void expression_key_positions(const Model& model, const std::string& expression, double q,
                              const Eigen::Ref<const Eigen::Matrix3f>& frame,
                              const Eigen::Ref<const RowMatrixXi>& bound_vertices,
                              const Eigen::Ref<const RowMatrixX3f>& bound_weights,
                              const Eigen::Ref<const Eigen::VectorXf>& falloff,
                              const Eigen::Ref<const RowMatrixX3f>& basis, Eigen::Ref<Eigen::VectorXf> scratch,
                              Eigen::Ref<RowMatrixX3f> out);

// The same keys in the face's own space, for models with few modes: row 0 the mean displacement
// S-bar framed and carried onto the face, row k the basis row U_k carried the same way ((K+1) x
// 3N). Carrying is linear, so a key is then basis + row 0 + sum_k c_k row k, c the expression's K
// coefficients at q: one streaming pass over K+2 arrays of the face's size, with no gather, which
// for K up to about 6 reads less memory than carrying D on every move.
RowMatrixXf carried_model_rows(const Model& model, const Eigen::Ref<const Eigen::Matrix3f>& frame,
                               Eigen::Index face_vertices, const Eigen::Ref<const RowMatrixXi>& bound_vertices,
                               const Eigen::Ref<const RowMatrixX3f>& bound_weights,
                               const Eigen::Ref<const Eigen::VectorXf>& falloff);

// out = basis + rows(0) + sum_k c_k rows(k) (rows from carried_model_rows); `out` may be `basis`.
void face_space_key_positions(const Model& model, const std::string& expression, double q,
                              const Eigen::Ref<const RowMatrixXf>& rows, const Eigen::Ref<const RowMatrixX3f>& basis,
                              Eigen::Ref<RowMatrixX3f> out);

}  // namespace hyojo

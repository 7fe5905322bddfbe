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

}  // namespace hyojo

// An expression's shape-key positions on a face: basis + the model's displacement carried across.
#include "hyojo/fit/key_positions.hpp"

#include "hyojo/error.hpp"
#include "hyojo/fit/face_fit.hpp"

namespace hyojo {

void expression_key_positions(const Model& model, const std::string& expression, double q,
                              const Eigen::Ref<const Eigen::Matrix3f>& frame,
                              const Eigen::Ref<const RowMatrixXi>& bound_vertices,
                              const Eigen::Ref<const RowMatrixX3f>& bound_weights,
                              const Eigen::Ref<const Eigen::VectorXf>& falloff,
                              const Eigen::Ref<const RowMatrixX3f>& basis, Eigen::Ref<Eigen::VectorXf> scratch,
                              Eigen::Ref<RowMatrixX3f> out) {
  const Eigen::Index n = basis.rows(), v = model.vertex_count;
  const bool bound = bound_vertices.rows() > 0;
  if (out.rows() != n)
    throw Error("key positions: the output has " + std::to_string(out.rows()) + " vertices, the face " +
                std::to_string(n));
  if (!bound && n != v)
    throw Error("key positions: the face has " + std::to_string(n) + " vertices, the model's template " +
                std::to_string(v) + "; fit the face to the model first");
  if (bound && (bound_vertices.rows() != n || bound_vertices.cols() != 3 || bound_weights.rows() != n ||
                falloff.size() != n))
    throw Error("key positions: the face's binding has " + std::to_string(bound_vertices.rows()) +
                " rows, the face " + std::to_string(n) + " vertices; fit the face again");
  if (scratch.size() != 3 * v) throw Error("key positions: the scratch array must hold 3 x the template's vertices");
  scratch.setZero();
  model.add_target_displacement(expression, q, scratch);
  const Eigen::Map<const RowMatrixX3f> d(scratch.data(), v, 3);
  const Eigen::Matrix3f& F = frame;
  // out_i = basis_i + F m_i, m_i the displacement at face vertex i; fixed-size, no temporaries.
  for (Eigen::Index i = 0; i < n; ++i) {
    if (bound)
      for (int b = 0; b < 3; ++b)
        if (bound_vertices(i, b) < 0 || bound_vertices(i, b) >= v)
          throw Error("key positions: the face's binding names a vertex outside the model's template; fit the "
                      "face again");
    const Eigen::RowVector3f m =
        bound ? Eigen::RowVector3f(falloff[i] * carried_value(bound_vertices, bound_weights, d, i)) : d.row(i);
    out.row(i) = basis.row(i) + m * F.transpose();
  }
}

}  // namespace hyojo

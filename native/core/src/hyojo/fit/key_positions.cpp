// An expression's shape-key positions on a face: basis + the model's displacement carried across.
#include "hyojo/fit/key_positions.hpp"

#include "hyojo/error.hpp"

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
  const float* d = scratch.data();
  const Eigen::Matrix3f& F = frame;
  // out_i = basis_i + F m_i, m_i the displacement at face vertex i; scalar code, no temporaries.
  for (Eigen::Index i = 0; i < n; ++i) {
    float x, y, z;
    if (bound) {
      x = y = z = 0.f;
      for (int b = 0; b < 3; ++b) {
        const int t = bound_vertices(i, b);
        if (t < 0 || t >= v)
          throw Error("key positions: the face's binding names a vertex outside the model's template; fit the "
                      "face again");
        const float w = bound_weights(i, b);
        x += w * d[3 * t];
        y += w * d[3 * t + 1];
        z += w * d[3 * t + 2];
      }
      x *= falloff[i];
      y *= falloff[i];
      z *= falloff[i];
    } else {
      x = d[3 * i];
      y = d[3 * i + 1];
      z = d[3 * i + 2];
    }
    out(i, 0) = basis(i, 0) + F(0, 0) * x + F(0, 1) * y + F(0, 2) * z;
    out(i, 1) = basis(i, 1) + F(1, 0) * x + F(1, 1) * y + F(1, 2) * z;
    out(i, 2) = basis(i, 2) + F(2, 0) * x + F(2, 1) * y + F(2, 2) * z;
  }
}

}  // namespace hyojo

// An expression's shape-key positions on a face: basis + the model's displacement carried across.
#include "hyojo/fit/key_positions.hpp"

#include "hyojo/error.hpp"
#include "hyojo/fit/face_fit.hpp"

namespace hyojo {
namespace {

// d_j <- F d_j for each template vertex j: framing the template's V rows before they are carried
// costs less than framing the face's N (an artist's mesh has N ~ 2V), and carrying is linear.
void frame_rows(const Eigen::Matrix3f& frame, Eigen::Ref<RowMatrixX3f> d) {
  const Eigen::Matrix3f Ft = frame.transpose();
  for (Eigen::Index j = 0; j < d.rows(); ++j) {
    const Eigen::RowVector3f row = d.row(j);
    d.row(j) = row * Ft;
  }
}

// out_i = basis_i + m_i, m_i the framed displacement at face vertex i (its own template vertex's,
// or carried across the binding). A template on arrays packed in rows of three (the bindings'
// numpy arrays), so every index is a compile-time multiple of 3, or on any strided Ref. False when
// the binding names a vertex outside the template.
template <class Vertices, class Weights, class Falloff, class Basis, class Out>
bool add_displacement(const Vertices& bound_vertices, const Weights& bound_weights, const Falloff& falloff,
                      const Eigen::Map<const RowMatrixX3f>& d, const Basis& basis, Out& out) {
  const Eigen::Index n = basis.rows();
  const auto v = static_cast<unsigned>(d.rows());
  if (bound_vertices.rows() == 0) {
    for (Eigen::Index i = 0; i < n; ++i) out.row(i) = basis.row(i) + d.row(i);
    return true;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    // One well-predicted branch for the three indices (negative ones wrap past v).
    if ((static_cast<unsigned>(bound_vertices(i, 0)) >= v) | (static_cast<unsigned>(bound_vertices(i, 1)) >= v) |
        (static_cast<unsigned>(bound_vertices(i, 2)) >= v))
      return false;
    out.row(i) = basis.row(i) + falloff[i] * carried_value(bound_vertices, bound_weights, d, i);
  }
  return true;
}

template <class M>
bool packed_rows(const M& m) {
  return m.rows() == 0 || m.outerStride() == 3;
}

template <class T>
Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 3, Eigen::RowMajor>> packed(const T* data, Eigen::Index rows) {
  return {data, rows, 3};
}

// Checks the face's arrays, then out = basis + carry(F d) for the template displacement in
// `scratch` (3V floats, framed in place).
void carry_framed(const Model& model, const Eigen::Ref<const Eigen::Matrix3f>& frame,
                  const Eigen::Ref<const RowMatrixXi>& bound_vertices, const Eigen::Ref<const RowMatrixX3f>& bound_weights,
                  const Eigen::Ref<const Eigen::VectorXf>& falloff, const Eigen::Ref<const RowMatrixX3f>& basis,
                  Eigen::Ref<Eigen::VectorXf> scratch, Eigen::Ref<RowMatrixX3f> out) {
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
  frame_rows(frame, Eigen::Map<RowMatrixX3f>(scratch.data(), v, 3));
  const Eigen::Map<const RowMatrixX3f> d(scratch.data(), v, 3);
  const bool packed_arrays = packed_rows(bound_vertices) && packed_rows(bound_weights) && packed_rows(basis) &&
                             packed_rows(out) && (!bound || bound_vertices.cols() == 3);
  bool in_range;
  if (packed_arrays) {
    Eigen::Map<RowMatrixX3f> packed_out(out.data(), n, 3);
    const Eigen::Map<const Eigen::VectorXf> packed_falloff(falloff.data(), falloff.size());
    in_range = add_displacement(packed(bound_vertices.data(), bound_vertices.rows()),
                                packed(bound_weights.data(), bound_weights.rows()), packed_falloff, d,
                                packed(basis.data(), n), packed_out);
  } else {
    in_range = add_displacement(bound_vertices, bound_weights, falloff, d, basis, out);
  }
  if (!in_range)
    throw Error("key positions: the face's binding names a vertex outside the model's template; fit the face again");
}

}  // namespace

void expression_key_positions(const Model& model, const std::string& expression, double q,
                              const Eigen::Ref<const Eigen::Matrix3f>& frame,
                              const Eigen::Ref<const RowMatrixXi>& bound_vertices,
                              const Eigen::Ref<const RowMatrixX3f>& bound_weights,
                              const Eigen::Ref<const Eigen::VectorXf>& falloff,
                              const Eigen::Ref<const RowMatrixX3f>& basis, Eigen::Ref<Eigen::VectorXf> scratch,
                              Eigen::Ref<RowMatrixX3f> out) {
  if (scratch.size() != 3 * model.vertex_count)
    throw Error("key positions: the scratch array must hold 3 x the template's vertices");
  scratch.setZero();
  model.add_target_displacement(expression, q, scratch);
  carry_framed(model, frame, bound_vertices, bound_weights, falloff, basis, scratch, out);
}

RowMatrixXf carried_model_rows(const Model& model, const Eigen::Ref<const Eigen::Matrix3f>& frame,
                               Eigen::Index face_vertices, const Eigen::Ref<const RowMatrixXi>& bound_vertices,
                               const Eigen::Ref<const RowMatrixX3f>& bound_weights,
                               const Eigen::Ref<const Eigen::VectorXf>& falloff) {
  const Eigen::Index k = model.pca.basis.rows(), v = model.vertex_count;
  RowMatrixXf rows(k + 1, 3 * face_vertices);
  Eigen::VectorXf scratch(3 * v);
  const RowMatrixX3f zero = RowMatrixX3f::Zero(face_vertices, 3);
  for (Eigen::Index r = 0; r <= k; ++r) {
    // Row 0 the mean: its coefficient is always 1. The pass carries `scratch` as the slider carries D.
    scratch = r == 0 ? Eigen::VectorXf(model.pca.mean) : Eigen::VectorXf(model.pca.basis.row(r - 1).transpose());
    Eigen::Map<RowMatrixX3f> out(rows.row(r).data(), face_vertices, 3);
    carry_framed(model, frame, bound_vertices, bound_weights, falloff, zero, scratch, out);
  }
  return rows;
}

void face_space_key_positions(const Model& model, const std::string& expression, double q,
                              const Eigen::Ref<const RowMatrixXf>& rows, const Eigen::Ref<const RowMatrixX3f>& basis,
                              Eigen::Ref<RowMatrixX3f> out) {
  const Eigen::Index n = basis.rows();
  if (rows.rows() != model.pca.basis.rows() + 1 || rows.cols() != 3 * n)
    throw Error("key positions: the carried rows are " + std::to_string(rows.rows()) + " x " +
                std::to_string(rows.cols()) + ", the model and face need " +
                std::to_string(model.pca.basis.rows() + 1) + " x " + std::to_string(3 * n) + "; carry them again");
  if (out.rows() != n)
    throw Error("key positions: the output has " + std::to_string(out.rows()) + " vertices, the face " +
                std::to_string(n));
  if (out.outerStride() != 3 || rows.outerStride() != rows.cols())
    throw Error("key positions: the output and the carried rows must be packed arrays");
  const int e = model.expression_id(expression);
  if (out.data() != basis.data()) out = basis;
  if (e < 0) return;
  const Eigen::VectorXf c = model.target_coefficients(e, q);
  add_mean_and_combination(rows.row(0).data(), rows.data() + rows.cols(), c.data(), c.size(), out.data(), 3 * n);
}

}  // namespace hyojo

// Non-rigid ICP (optimal-step, per-vertex affine) and the full template-to-scan registration.
#include "hyojo/registration/registration.hpp"

#include <nanoflann.hpp>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <memory>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

#include "hyojo/error.hpp"
#include "hyojo/registration/surface_warp.hpp"

namespace hyojo::registration {

namespace {

// Fan-triangulates polygons, checking indices against `vertex_count`.
std::vector<Eigen::Vector3i> triangles_of(const Mesh& m, int vertex_count, const std::string& what) {
  std::vector<Eigen::Vector3i> tris;
  if (m.face_offsets.empty()) return tris;
  if (m.face_offsets.back() != static_cast<int>(m.face_indices.size()))
    throw Error(what + ": face_offsets do not match face_indices");
  for (int f = 0; f + 1 < static_cast<int>(m.face_offsets.size()); ++f) {
    const int b = m.face_offsets[f], e = m.face_offsets[f + 1];
    if (e < b) throw Error(what + ": face_offsets are not increasing at face " + std::to_string(f));
    for (int k = b; k < e; ++k)
      if (m.face_indices[k] < 0 || m.face_indices[k] >= vertex_count)
        throw Error(what + ": face " + std::to_string(f) + " has an out-of-range vertex index");
    for (int k = b + 1; k + 1 < e; ++k)
      tris.emplace_back(m.face_indices[b], m.face_indices[k], m.face_indices[k + 1]);
  }
  return tris;
}

// Area-weighted vertex normals, oriented so that most of the surface faces +z (out of the face in
// the normalised frame), which makes the test independent of the files' winding.
RowMatrixXd vertex_normals(const Eigen::Ref<const RowMatrixXd>& V, const std::vector<Eigen::Vector3i>& tris) {
  RowMatrixXd N = RowMatrixXd::Zero(V.rows(), 3);
  for (const auto& t : tris) {
    const Eigen::Vector3d a = V.row(t[0]).transpose(), b = V.row(t[1]).transpose(), c = V.row(t[2]).transpose();
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) N.row(t[k]) += n;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double l = N.row(i).norm();
    if (l > 0) N.row(i) /= l;
  }
  return N;
}

struct CloudAdaptor {
  const std::vector<float>* xyz;
  size_t kdtree_get_point_count() const { return xyz->size() / 3; }
  float kdtree_get_pt(size_t i, size_t d) const { return (*xyz)[3 * i + d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::uint32_t>;

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5) with barycentrics.
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c, Eigen::Vector3d& bary) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) { bary = {1, 0, 0}; return a; }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) { bary = {0, 1, 0}; return b; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    bary = {1 - v, v, 0};
    return a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) { bary = {0, 0, 1}; return c; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    bary = {1 - w, 0, w};
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    bary = {0, 1 - w, w};
    return b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  bary = {1 - v - w, v, w};
  return a + ab * v + ac * w;
}

// The scan as a closest-point oracle: k-d tree on vertices, then the triangles around the nearest.
class ScanSurface {
 public:
  ScanSurface(const Eigen::Ref<const RowMatrixXd>& V, const Mesh& topology, const std::string& what)
      : V_(V), xyz_(static_cast<size_t>(V.size())), adaptor_{&xyz_} {
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      for (int d = 0; d < 3; ++d) xyz_[3 * i + d] = static_cast<float>(V(i, d));
    tris_ = triangles_of(topology, static_cast<int>(V.rows()), what);
    // Vertex -> incident triangles (CSR) and which triangle edges lie on the border.
    start_.assign(V.rows() + 1, 0);
    for (const auto& t : tris_)
      for (int k = 0; k < 3; ++k) ++start_[t[k] + 1];
    for (Eigen::Index i = 0; i < V.rows(); ++i) start_[i + 1] += start_[i];
    incident_.resize(start_.back());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int f = 0; f < static_cast<int>(tris_.size()); ++f)
      for (int k = 0; k < 3; ++k) incident_[fill[tris_[f][k]]++] = f;
    std::unordered_map<std::uint64_t, int> edge_count;
    edge_count.reserve(tris_.size() * 2);
    auto key = [](int a, int b) {
      if (a > b) std::swap(a, b);
      return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
    };
    for (const auto& t : tris_)
      for (int k = 0; k < 3; ++k) ++edge_count[key(t[(k + 1) % 3], t[(k + 2) % 3])];
    border_.resize(tris_.size());
    normals_.resize(tris_.size(), 3);
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    double abs_z = 0;
    for (size_t f = 0; f < tris_.size(); ++f) {
      const auto& t = tris_[f];
      for (int k = 0; k < 3; ++k) border_[f][k] = edge_count[key(t[(k + 1) % 3], t[(k + 2) % 3])] == 1;
      const Eigen::Vector3d a = V.row(t[0]).transpose(), b = V.row(t[1]).transpose(), c = V.row(t[2]).transpose();
      const Eigen::Vector3d n = (b - a).cross(c - a);
      total += n;
      abs_z += std::abs(n.z());
      const double l = n.norm();
      normals_.row(f) = (l > 0 ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero()).transpose();
    }
    if (total.z() < -0.1 * abs_z) normals_ = -normals_;  // clearly backward-wound: flip
    tree_ = std::make_unique<KdTree>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree_->buildIndex();
  }

  bool has_triangles() const { return !tris_.empty(); }

  struct Hit {
    Eigen::Vector3d point, normal = Eigen::Vector3d::Zero(), bary{1, 0, 0};
    int triangle = -1, vertex = -1;
    bool border = false;
  };

  Hit closest(const Eigen::Vector3d& q) const {
    const float qf[3] = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
    std::uint32_t idx = 0;
    float d2 = 0;
    tree_->knnSearch(qf, 1, &idx, &d2);
    Hit h;
    h.vertex = static_cast<int>(idx);
    h.point = V_.row(idx).transpose();
    double best = (h.point - q).squaredNorm();
    bool on_triangle = false;
    for (int k = start_[idx]; k < start_[idx + 1]; ++k) {
      const int f = incident_[k];
      const auto& t = tris_[f];
      Eigen::Vector3d bary;
      const Eigen::Vector3d p = closest_on_triangle(q, V_.row(t[0]).transpose(), V_.row(t[1]).transpose(),
                                                    V_.row(t[2]).transpose(), bary);
      const double d = (p - q).squaredNorm();
      if (!on_triangle || d < best) {
        on_triangle = true;
        best = d;
        h.point = p;
        h.bary = bary;
        h.triangle = f;
      }
    }
    if (h.triangle >= 0) {
      h.normal = normals_.row(h.triangle).transpose();
      for (int k = 0; k < 3; ++k)
        if (border_[h.triangle][k] && h.bary[k] < 1e-9) h.border = true;
    }
    return h;
  }

  const Eigen::Vector3i& triangle(int f) const { return tris_[f]; }

 private:
  Eigen::Ref<const RowMatrixXd> V_;
  std::vector<float> xyz_;
  CloudAdaptor adaptor_;
  std::vector<Eigen::Vector3i> tris_;
  std::vector<int> start_, incident_;
  std::vector<std::array<bool, 3>> border_;
  RowMatrixXd normals_;
  std::unique_ptr<KdTree> tree_;
};

template <typename T>
T stage_value(const std::vector<T>& v, size_t stage, const char* name) {
  if (v.empty()) throw Error(std::string("registration options: '") + name + "' is empty");
  return v[std::min(stage, v.size() - 1)];
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Robust point-to-plane rigid ICP of P onto the scan (lengths in cm): Tukey weights on the normal
// residual with a shrinking cut-off, so the parts of the face that moved do not pull the pose.
Similarity rigid_align(const RowMatrixXd& P, const std::vector<Eigen::Vector3i>& tris, const ScanSurface& scan,
                       int data_n) {
  Similarity total;
  RowMatrixXd Q = P;
  const Eigen::RowVector3d centre = P.topRows(data_n).colwise().mean();
  const int n = static_cast<int>(P.rows());
  const int iterations = 30;
  for (int it = 0; it < iterations; ++it) {
    const double cut = 0.5 - 0.35 * it / (iterations - 1.0);  // 5 mm -> 1.5 mm
    const RowMatrixXd N = vertex_normals(Q, tris);
    const double flip = N.col(2).sum() < -0.1 * N.col(2).cwiseAbs().sum() ? -1.0 : 1.0;
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
#pragma omp parallel
    {
      Eigen::Matrix<double, 6, 6> Al = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> bl = Eigen::Matrix<double, 6, 1>::Zero();
#pragma omp for schedule(dynamic, 256) nowait
      for (int i = 0; i < std::min(n, data_n); ++i) {
        const Eigen::Vector3d p = Q.row(i).transpose();
        const ScanSurface::Hit h = scan.closest(p);
        if (h.triangle < 0 || h.border) continue;
        if (flip * N.row(i).dot(h.normal.transpose()) < 0.5) continue;
        const double r = h.normal.dot(p - h.point);
        if (std::abs(r) >= cut) continue;
        const double u = 1.0 - (r / cut) * (r / cut), w = u * u;
        Eigen::Matrix<double, 6, 1> J;
        J << (p - centre.transpose()).cross(h.normal), h.normal;
        Al += w * J * J.transpose();
        bl -= w * r * J;
      }
#pragma omp critical
      {
        A += Al;
        b += bl;
      }
    }
    if (A.trace() <= 0) break;
    const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
    if (!x.allFinite()) break;
    const double angle = x.head<3>().norm();
    Similarity step;
    if (angle > 0) step.R = Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix();
    step.t = centre.transpose() - step.R * centre.transpose() + x.tail<3>();
    Q = step.apply_rows(Q);
    total = total.then(step);
    if (angle < 1e-6 && x.tail<3>().norm() < 1e-5) break;
  }
  return total;
}

}  // namespace

NicpResult nonrigid_icp(const Eigen::Ref<const RowMatrixXd>& T, const Mesh& template_topology,
                        const Eigen::Ref<const RowMatrixXd>& S, const Mesh& scan_topology,
                        const std::vector<NicpAnchor>& anchors, const NicpOptions& o, double mm_per_unit,
                        int data_vertex_count, const ProgressFn& progress) {
  const int n = static_cast<int>(T.rows());
  if (n == 0) throw Error("template: no vertices");
  if (S.rows() == 0) throw Error("scan: no vertices");
  if (!T.allFinite()) throw Error("template: vertices are not finite");
  if (!S.allFinite()) throw Error("scan: vertices are not finite");
  if (!(mm_per_unit > 0)) throw Error("registration: mm_per_unit must be positive");
  for (const auto& a : anchors)
    if (a.vertex < 0 || a.vertex >= n || !a.source.allFinite() || !a.target.allFinite())
      throw Error("registration: a landmark anchor is out of range or not finite");
  const int data_n = data_vertex_count < 0 ? n : std::min(n, data_vertex_count);
  const auto ttris = triangles_of(template_topology, n, "template");
  const auto edges = mesh_edges(template_topology, n);
  const ScanSurface scan(S, scan_topology, "scan");
  const double cm_per_unit = mm_per_unit / 10.0;
  const double gamma = o.translation_weight / cm_per_unit;
  const double cos_max = std::cos(o.max_normal_angle_deg * M_PI / 180.0);
  const size_t stages = o.stiffness.size();
  if (stages == 0) throw Error("registration options: 'stiffness' is empty");

  // X: 4n x 3, vertex i ends at [v_i^T 1] X_i. Starts as identity.
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(4 * n, 3);
  for (int i = 0; i < n; ++i) X.block<3, 3>(4 * i, 0).setIdentity();
  auto positions = [&](const Eigen::MatrixXd& Xc) {
    RowMatrixXd P(n, 3);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
      P.row(i) = T.row(i) * Xc.block<3, 3>(4 * i, 0) + Xc.row(4 * i + 3);
    return P;
  };

  NicpResult r;
  r.closest.resize(n, 3);
  r.triangle.assign(n, -1);
  r.barycentric.setZero(n, 3);
  r.matched.assign(n, 0);
  std::vector<double> w(n, 0.0);
  RowMatrixXd target(n, 3);
  std::vector<Eigen::RowVector3d> normal_at(n, Eigen::RowVector3d::Zero());

  auto match = [&](const RowMatrixXd& P, double max_dist) {
    const RowMatrixXd N = vertex_normals(P, ttris);
    // Flip only a clearly backward-wound surface (a closed one sums to about zero).
    const double flip = N.col(2).sum() < -0.1 * N.col(2).cwiseAbs().sum() ? -1.0 : 1.0;
#pragma omp parallel for schedule(dynamic, 256)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = P.row(i).transpose();
      const ScanSurface::Hit h = scan.closest(p);
      r.closest.row(i) = h.point.transpose();
      r.triangle[i] = h.triangle;
      normal_at[i] = h.normal.transpose();
      r.barycentric.row(i) = h.bary.transpose();
      bool ok = i < data_n && (h.point - p).norm() <= max_dist;
      if (ok && o.reject_boundary && h.border) ok = false;
      if (ok && h.triangle >= 0 && flip * N.row(i).dot(h.normal.transpose()) < cos_max) ok = false;
      r.matched[i] = ok ? 1 : 0;
    }
  };

  // The normal equations keep one sparsity pattern for the whole run (a full 4x4 block per
  // vertex, diagonal 4x4 blocks per edge), so the ordering is computed once.
  using SpMat = Eigen::SparseMatrix<double>;
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> solver;  // refactorised at the start of each stage
  bool analysed = false;
  std::vector<Eigen::Triplet<double>> trips;
  trips.reserve(static_cast<size_t>(16) * n + 16 * edges.size());
  const double eps = 1e-8;
  const double G2[4] = {1, 1, 1, gamma * gamma};
  int iter_total = 0;

  for (size_t stage = 0; stage < stages; ++stage) {
    const double alpha = o.stiffness[stage];
    const double beta = stage_value(o.landmark_weight, stage, "landmark_weight");
    const double max_dist = stage_value(o.max_distance_mm, stage, "max_distance_mm") / mm_per_unit;
    for (int it = 0; it < std::max(1, o.iterations_per_stage); ++it) {
      const RowMatrixXd P = positions(X);
      match(P, max_dist);
      // The matrix depends only on which vertices carry data (the template positions are fixed),
      // so a stage keeps its first matched set and one factorisation; a vertex that loses its
      // match later in the stage is held where it is instead.
      const bool refactor = it == 0 || o.direct_solver;
      if (refactor) {
        for (int i = 0; i < n; ++i) w[i] = r.matched[i] ? 1.0 : 0.0;
      }
      for (int i = 0; i < n; ++i) {
        if (!r.matched[i]) {
          target.row(i) = P.row(i);
        } else if (o.point_to_plane && r.triangle[i] >= 0) {
          // Only the normal offset pulls: the tangential position is left to the stiffness and
          // the landmarks, so vertices do not slide along the surface towards closest points.
          const Eigen::RowVector3d nq = normal_at[i];
          target.row(i) = P.row(i) + (r.closest.row(i) - P.row(i)).dot(nq) * nq;
        } else {
          target.row(i) = r.closest.row(i);
        }
      }
      trips.clear();
      Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4 * n, 3);
      std::vector<Eigen::Matrix4d> blocks(n, Eigen::Matrix4d::Zero());
      for (int i = 0; i < n; ++i) {
        if (w[i] > 0) {
          Eigen::Vector4d v;
          v << T.row(i).transpose(), 1.0;
          blocks[i] += w[i] * v * v.transpose();
          B.block<4, 3>(4 * i, 0) += w[i] * v * target.row(i);
        }
        blocks[i].diagonal().array() += eps;
        B.block<4, 3>(4 * i, 0) += eps * X.block<4, 3>(4 * i, 0);
      }
      for (const auto& a : anchors) {
        Eigen::Vector4d v;
        v << a.source, 1.0;
        blocks[a.vertex] += beta * beta * v * v.transpose();
        B.block<4, 3>(4 * a.vertex, 0) += beta * beta * v * a.target.transpose();
      }
      const double a2 = alpha * alpha;
      for (const auto& [i, j] : edges)
        for (int k = 0; k < 4; ++k) {
          const double g = a2 * G2[k];
          blocks[i](k, k) += g;
          blocks[j](k, k) += g;
          trips.emplace_back(4 * std::max(i, j) + k, 4 * std::min(i, j) + k, -g);
        }
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 4; ++c)
          for (int rr = c; rr < 4; ++rr) trips.emplace_back(4 * i + rr, 4 * i + c, blocks[i](rr, c));
      Eigen::MatrixXd Xn;
      if (refactor) {
        SpMat A(4 * n, 4 * n);
        A.setFromTriplets(trips.begin(), trips.end());
        if (!analysed) {
          solver.analyzePattern(A);
          analysed = true;
        }
        solver.factorize(A);
        if (solver.info() != Eigen::Success) throw Error("registration: the NICP system could not be factorised");
      }
      Xn = solver.solve(B);
      if (!Xn.allFinite()) throw Error("registration: the NICP solve diverged");
      const RowMatrixXd Pn = positions(Xn);
      const double moved = (Pn - P).rowwise().norm().maxCoeff();
      X.swap(Xn);
      ++iter_total;
      report(progress, (stage + (it + 1.0) / o.iterations_per_stage) / stages, "non-rigid ICP");
      if (moved * mm_per_unit < o.convergence_mm) break;
    }
  }
  r.vertices = positions(X);
  match(r.vertices, stage_value(o.max_distance_mm, stages - 1, "max_distance_mm") / mm_per_unit);
  r.anchors.resize(static_cast<Eigen::Index>(anchors.size()), 3);
  for (size_t k = 0; k < anchors.size(); ++k) {
    const int i = anchors[k].vertex;
    r.anchors.row(k) = anchors[k].source.transpose() * X.block<3, 3>(4 * i, 0) + X.row(4 * i + 3);
  }
  r.iterations = iter_total;
  return r;
}

RegistrationResult register_scan(const Mesh& tmesh, const Landmarks& tlm, const Mesh& smesh, const Landmarks& slm,
                                 const RegistrationOptions& opt, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  check_finite(tmesh.vertices, "template");
  check_finite(smesh.vertices, "scan");
  validate_landmarks(tlm, "template landmarks");
  validate_landmarks(slm, "scan landmarks");
  if (tmesh.vertex_count() == 0) throw Error("template: no vertices");
  if (smesh.vertex_count() == 0) throw Error("scan: no vertices");
  if (smesh.colors.rows() != 0 && smesh.colors.rows() != smesh.vertex_count())
    throw Error("scan: colors must have one row per vertex");

  RegistrationResult res;
  auto units_of = [](const std::string& given, const Landmarks& lm, const std::string& what) {
    if (!given.empty()) return given;
    if (!lm.units.empty()) return lm.units;
    return detect_units(lm, what);
  };
  const std::string tu = units_of(opt.template_units, tlm, "template landmarks");
  const std::string su = units_of(opt.scan_units, slm, "scan landmarks");
  const double kt = cm_per_unit(tu, "template"), ks = cm_per_unit(su, "scan");
  res.report.template_units = tu;
  res.report.scan_units = su;

  // Both faces into the scan's normalised frame; the template also changes units to the scan's.
  res.scan_to_normalized = normalization_transform(slm, "scan landmarks", opt.scale_to_ipd);
  res.template_to_normalized = normalization_transform(tlm, "template landmarks", opt.scale_to_ipd);
  if (!(opt.scale_to_ipd > 0)) res.template_to_normalized.s = kt / ks;
  res.template_to_normalized.t = -res.template_to_normalized.s *
                                 (res.template_to_normalized.R * tlm.point("glabella", "template landmarks"));
  // Internal work frame: normalised, in centimetres (the option lengths and stiffness assume it).
  const double c = ks / res.scan_to_normalized.s;
  Similarity to_internal;
  to_internal.s = c;

  const Similarity Tt = res.template_to_normalized.then(to_internal);
  const Similarity Ts = res.scan_to_normalized.then(to_internal);
  const RowMatrixXd TV0 = Tt.apply_rows(tmesh.vertices.cast<double>());
  const bool has_initial = opt.initial_vertices.rows() != 0;
  if (has_initial) {
    if (opt.initial_vertices.rows() != tmesh.vertex_count())
      throw Error("initial_vertices: " + std::to_string(opt.initial_vertices.rows()) + " rows but the template has " +
                  std::to_string(tmesh.vertex_count()) + " vertices");
    check_finite(opt.initial_vertices, "initial_vertices");
  }
  RowMatrixXd TV = has_initial ? RowMatrixXd(opt.initial_vertices.cast<double>() * c) : TV0;
  const RowMatrixXd SV = Ts.apply_rows(smesh.vertices.cast<double>());
  if (has_initial && opt.align_initial) {
    report(progress, 0.01, "rigid alignment");
    const ScanSurface surface(SV, smesh, "scan");
    const int data_n = opt.data_vertex_count < 0 ? static_cast<int>(TV.rows())
                                                 : std::min(static_cast<int>(TV.rows()), opt.data_vertex_count);
    const Similarity a = rigid_align(TV, triangles_of(tmesh, tmesh.vertex_count(), "template"), surface, data_n);
    TV = a.apply_rows(TV);
    res.initial_alignment = a;
    res.initial_alignment.t /= c;  // internal centimetres -> the scan's normalised units
  }

  // Landmarks named in both files.
  std::vector<int> ti, si;
  for (int k = 0; k < tlm.size(); ++k) {
    if (std::find(opt.ignore_landmarks.begin(), opt.ignore_landmarks.end(), tlm.names[k]) != opt.ignore_landmarks.end())
      continue;
    const int j = slm.find(tlm.names[k]);
    if (j >= 0) { ti.push_back(k); si.push_back(j); }
  }
  if (ti.size() < 4)
    throw Error("scan landmarks: only " + std::to_string(ti.size()) + " landmarks are shared with the template (need 4)");
  RowMatrixXd tl(ti.size(), 3), sl(ti.size(), 3);
  std::vector<int> anchor_vertex(ti.size());
  for (size_t k = 0; k < ti.size(); ++k) {
    tl.row(k) = Tt.apply(Eigen::Vector3d(tlm.points.row(ti[k]).transpose().cast<double>())).transpose();
    sl.row(k) = Ts.apply(Eigen::Vector3d(slm.points.row(si[k]).transpose().cast<double>())).transpose();
    // Each landmark rides on the affine transform of its nearest template vertex.
    Eigen::Index best = 0;
    (TV0.rowwise() - tl.row(k)).rowwise().squaredNorm().minCoeff(&best);
    anchor_vertex[k] = static_cast<int>(best);
    // On a start shape the landmark keeps its offset from that vertex.
    if (has_initial) tl.row(k) += TV.row(best) - TV0.row(best);
  }
  report(progress, 0.02, "coarse warp");
  RowMatrixXd warped = TV, warped_lm = tl;
  // A start shape already has the subject's form: only the surface warp moves it (fading).
  if (opt.coarse_tps && !has_initial) {
    // Landmarks defined as the same template point (subnasale is lm33) would make the spline singular.
    // Landmarks close together on the template that the scan pulls far apart (inner lips of a
    // closed template on an open mouth) would fold space around them; with the surface warp on,
    // they are left to it.
    std::vector<bool> conflict(tl.rows(), false);
    if (opt.surface_warp)
      for (Eigen::Index k = 0; k < tl.rows(); ++k)
        for (Eigen::Index j = k + 1; j < tl.rows(); ++j) {
          const double dt = (tl.row(j) - tl.row(k)).norm(), ds = (sl.row(j) - sl.row(k)).norm();
          if (dt < 1.0 && dt > 1e-6 && ds > 3.0 * dt + 0.3) conflict[j] = conflict[k] = true;  // cm
        }
    std::vector<Eigen::Index> keep;
    for (Eigen::Index k = 0; k < tl.rows(); ++k) {
      bool dup = conflict[k];
      for (Eigen::Index j : keep) dup = dup || (tl.row(j) - tl.row(k)).norm() < 1e-6;
      if (!dup) keep.push_back(k);
    }
    RowMatrixXd tk(keep.size(), 3), sk(keep.size(), 3);
    for (size_t k = 0; k < keep.size(); ++k) {
      tk.row(k) = tl.row(keep[k]);
      sk.row(k) = sl.row(keep[k]);
    }
    const ThinPlateSpline tps = fit_tps(tk, sk, opt.tps_regularization_mm / 10.0, "landmarks");
    warped = tps.apply(TV);
    warped_lm = tps.apply(tl);
  }
  std::vector<bool> moved;  // landmarks whose offset is more than noise (tracking)
  if (opt.surface_warp) {
    RowMatrixXd residual = sl - warped_lm;
    moved.assign(ti.size(), true);
    if (has_initial)
      for (Eigen::Index k = 0; k < residual.rows(); ++k) {
        const double len = residual.row(k).norm(), noise = opt.track_landmark_noise_mm / 10.0;
        residual.row(k) *= len > noise ? 1.0 - (noise * noise) / (len * len) : 0.0;  // garrote
        moved[k] = len > noise;
      }
    const RowMatrixXd correction = biharmonic_interpolate(tmesh, tmesh.vertex_count(), anchor_vertex, residual,
                                                          has_initial ? opt.track_decay_hops : 0.0);
    warped += correction;
    for (size_t k = 0; k < ti.size(); ++k) warped_lm.row(k) += correction.row(anchor_vertex[k]);
  }
  std::vector<NicpAnchor> anchors;
  for (size_t k = 0; k < ti.size(); ++k)
    anchors.push_back({anchor_vertex[k], warped_lm.row(k).transpose(), sl.row(k).transpose()});
  // Tracking: a landmark that did not clearly move holds the warped shape instead of its noisy
  // position; one that moved pulls to where it was marked (the warp shortened its offset).
  if (has_initial && opt.surface_warp)
    for (size_t k = 0; k < ti.size(); ++k)
      if (!moved[k]) anchors[k].target = warped_lm.row(k).transpose();
  const ProgressFn sub = progress ? ProgressFn([&](double f, const std::string& w) { progress(0.05 + 0.9 * f, w); })
                                  : ProgressFn();
  const NicpResult nr = nonrigid_icp(warped, tmesh, SV, smesh, anchors, opt.nicp, 10.0, opt.data_vertex_count, sub);

  const int n = tmesh.vertex_count();
  const RowMatrixXd normalized = nr.vertices / c;
  res.vertices_normalized = normalized.cast<float>();
  res.vertices_scan = res.scan_to_normalized.inverse().apply_rows(normalized).cast<float>();
  res.matched = nr.matched;
  if (smesh.colors.rows() == smesh.vertex_count()) {
    res.colors.resize(n, 3);
    // Colours: barycentric on the hit triangle (rebuilt here to stay independent of ScanSurface).
    const auto stris = triangles_of(smesh, smesh.vertex_count(), "scan");
    for (int i = 0; i < n; ++i) {
      const int f = nr.triangle[i];
      if (f >= 0) {
        const auto& t = stris[f];
        const Eigen::RowVector3d col = nr.barycentric(i, 0) * smesh.colors.row(t[0]).cast<double>() +
                                       nr.barycentric(i, 1) * smesh.colors.row(t[1]).cast<double>() +
                                       nr.barycentric(i, 2) * smesh.colors.row(t[2]).cast<double>();
        res.colors.row(i) = col.cast<float>();
      } else {
        // A point cloud: the colour of the nearest scan vertex.
        Eigen::Index best = 0;
        (SV.rowwise() - nr.closest.row(i)).rowwise().squaredNorm().minCoeff(&best);
        res.colors.row(i) = smesh.colors.row(best);
      }
    }
  }
  std::vector<double> dist;
  for (int i = 0; i < n; ++i)
    if (nr.matched[i]) dist.push_back((nr.vertices.row(i) - nr.closest.row(i)).norm() * 10.0);
  auto& rep = res.report;
  rep.matched_count = static_cast<int>(dist.size());
  rep.unmatched_fraction = 1.0 - static_cast<double>(dist.size()) / n;
  double sum = 0;
  for (double d : dist) sum += d;
  rep.mean_distance_mm = dist.empty() ? 0 : sum / dist.size();
  rep.p95_distance_mm = percentile(dist, 0.95);
  rep.landmark_count = static_cast<int>(anchors.size());
  double lsum = 0, lmax = 0;
  for (size_t k = 0; k < anchors.size(); ++k) {
    const double d = (nr.anchors.row(k) - sl.row(k)).norm() * 10.0;
    lsum += d;
    lmax = std::max(lmax, d);
  }
  rep.landmark_mean_mm = lsum / anchors.size();
  rep.landmark_max_mm = lmax;
  rep.iterations = nr.iterations;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(progress, 1.0, "done");
  return res;
}

}  // namespace hyojo::registration

// Non-rigid ICP (optimal-step, per-vertex affine) and the full template-to-scan registration.
#include "hyojo/registration/registration.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <omp.h>
#include <unordered_map>
#include <variant>

#include "hyojo/error.hpp"
#include "hyojo/registration/nested_dissection.hpp"
#include "hyojo/registration/surface_warp.hpp"
#include "chunked_sum.hpp"
#include "scan_surface.hpp"

namespace hyojo::registration {

namespace {

template <typename T>
T stage_value(const std::vector<T>& v, size_t stage, const char* name) {
  if (v.empty()) throw Error(std::string("registration options: '") + name + "' is empty");
  return v[std::min(stage, v.size() - 1)];
}

// This thread's OpenMP thread count for one registration, restored afterwards.
class ScopedOmpThreads {
 public:
  explicit ScopedOmpThreads(int threads) : saved_(omp_get_max_threads()) {
    if (threads > 0) omp_set_num_threads(threads);
  }
  ~ScopedOmpThreads() { omp_set_num_threads(saved_); }
  ScopedOmpThreads(const ScopedOmpThreads&) = delete;
  ScopedOmpThreads& operator=(const ScopedOmpThreads&) = delete;

 private:
  int saved_;
};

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
    struct NormalEquations {
      Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    };
    const NormalEquations sum = chunked_sum(
        std::min(n, data_n), NormalEquations{},
        [&](int i, NormalEquations& part) {
          const Eigen::Vector3d p = Q.row(i).transpose();
          const ScanSurface::Hit h = scan.closest(p);
          if (h.triangle < 0 || h.border) return;
          if (flip * N.row(i).dot(h.normal.transpose()) < 0.5) return;
          const double r = h.normal.dot(p - h.point);
          if (std::abs(r) >= cut) return;
          const double u = 1.0 - (r / cut) * (r / cut), w = u * u;
          Eigen::Matrix<double, 6, 1> J;
          J << (p - centre.transpose()).cross(h.normal), h.normal;
          part.A += w * J * J.transpose();
          part.b -= w * r * J;
        },
        [](NormalEquations& total, const NormalEquations& part) {
          total.A += part.A;
          total.b += part.b;
        });
    const Eigen::Matrix<double, 6, 6>& A = sum.A;
    const Eigen::Matrix<double, 6, 1>& b = sum.b;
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

// How far the scan's surface lies from the shape X near each anchor vertex: the median
// point-to-plane distance of X's vertices within `radius` of it (frame units; infinity when none
// of them finds the scan). Near zero where the face did not move, whatever its landmarks say.
std::vector<double> surface_change_near(const RowMatrixXd& X, const ScanSurface& scan, const std::vector<int>& anchors,
                                        double radius) {
  const int n = static_cast<int>(X.rows());
  std::vector<double> distance(n, -1.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = X.row(i).transpose();
    const ScanSurface::Hit h = scan.closest(p);
    if (h.triangle >= 0 && !h.border) distance[i] = std::abs(h.normal.dot(p - h.point));
  }
  std::vector<double> out;
  for (int a : anchors) {
    std::vector<double> near;
    for (int i = 0; i < n; ++i)
      if (distance[i] >= 0 && (X.row(i) - X.row(a)).squaredNorm() < radius * radius) near.push_back(distance[i]);
    out.push_back(near.empty() ? std::numeric_limits<double>::infinity() : percentile(near, 0.5));
  }
  return out;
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
  using NestedDissectionLDLT = Eigen::SimplicialLDLT<SpMat, Eigen::Lower, BlockNestedDissection<4>>;
  using AmdLDLT = Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>>;
  std::variant<NestedDissectionLDLT, AmdLDLT> solver;  // refactorised at the start of each stage
  if (!o.nested_dissection) solver.emplace<AmdLDLT>();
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
        std::visit([&](auto& s) {
          if (!analysed) s.analyzePattern(A);
          s.factorize(A);
          if (s.info() != Eigen::Success) throw Error("registration: the NICP system could not be factorised");
        }, solver);
        analysed = true;
      }
      Xn = std::visit([&](auto& s) -> Eigen::MatrixXd { return s.solve(B); }, solver);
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
  if (opt.threads < 0) throw Error("registration options: 'threads' must be 0 (all cores) or more");
  const ScopedOmpThreads threads(opt.threads);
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
  if (opt.expression_modes.rows() != 0) {
    if (opt.expression_modes.cols() != 3 * static_cast<Eigen::Index>(tmesh.vertex_count()))
      throw Error("expression blendshapes: " + std::to_string(opt.expression_modes.cols() / 3) +
                  " vertices but the template has " + std::to_string(tmesh.vertex_count()));
    if (!opt.expression_modes.allFinite()) throw Error("expression blendshapes: values are not finite");
  }
  RowMatrixXd TV = has_initial ? RowMatrixXd(opt.initial_vertices.cast<double>() * c) : TV0;
  const RowMatrixXd SV = Ts.apply_rows(smesh.vertices.cast<double>());
  std::unique_ptr<ScanSurface> surface;  // built once while tracking (alignment and motion gate)
  if (has_initial) surface = std::make_unique<ScanSurface>(SV, smesh, "scan");
  Similarity alignment;  // of the start shape, internal frame
  if (has_initial && opt.align_initial) {
    report(progress, 0.01, "rigid alignment");
    const int data_n = opt.data_vertex_count < 0 ? static_cast<int>(TV.rows())
                                                 : std::min(static_cast<int>(TV.rows()), opt.data_vertex_count);
    alignment = rigid_align(TV, triangles_of(tmesh, tmesh.vertex_count(), "template"), *surface, data_n);
    TV = alignment.apply_rows(TV);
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
  }
  // A shape prior fitted to the scan becomes the start shape.
  const bool use_prior = !has_initial && !opt.shape_prior.empty();
  if (use_prior) {
    report(progress, 0.01, "shape prior");
    const ShapePriorFit fit = fit_shape_prior(opt.shape_prior.transformed(Tt), tmesh, SV, smesh, anchor_vertex, sl,
                                              opt.shape_prior_options, 10.0, opt.data_vertex_count);
    TV = fit.vertices;
    res.shape_prior_weights = fit.weights;
  }
  // Tracking with the template's blendshapes: their weights and the pose fitted on the start shape.
  if (has_initial && opt.expression_modes.rows() != 0) {
    report(progress, 0.015, "expression blendshapes");
    ShapePrior blendshapes;
    blendshapes.mean = RowMatrixXd::Zero(TV.rows(), 3);
    blendshapes.modes = opt.expression_modes;
    blendshapes = blendshapes.transformed(Tt.then(alignment));  // the deltas rotate and scale with the face
    blendshapes.mean = TV;
    const ShapePriorFit fit = fit_shape_prior(blendshapes, tmesh, SV, smesh, anchor_vertex, sl,
                                              opt.expression_prior_options, 10.0, opt.data_vertex_count);
    TV = fit.vertices;
    alignment = alignment.then(fit.pose);
    res.expression_weights = fit.weights;
  }
  res.initial_alignment = alignment;
  res.initial_alignment.t /= c;  // internal centimetres -> the scan's normalised units
  const bool from_start_shape = has_initial || use_prior;
  // On a start shape each landmark keeps its offset from its vertex.
  if (from_start_shape)
    for (size_t k = 0; k < ti.size(); ++k) tl.row(k) += TV.row(anchor_vertex[k]) - TV0.row(anchor_vertex[k]);
  report(progress, 0.02, "coarse warp");
  RowMatrixXd warped = TV, warped_lm = tl;
  // A start shape already has the subject's form: only the surface warp moves it (fading).
  if (opt.coarse_tps && !from_start_shape) {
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
    // While tracking, a landmark where the scan's surface did not move keeps the start shape
    // whatever its marked position says (that offset is marking noise).
    std::vector<double> gate(ti.size(), 1.0);
    if (has_initial && opt.track_static_surface_mm > 0) {
      const std::vector<double> change = surface_change_near(TV, *surface, anchor_vertex, 0.8);
      const double lo = opt.track_static_surface_mm / 10.0;
      for (size_t k = 0; k < ti.size(); ++k) gate[k] = std::clamp((change[k] - lo) / lo, 0.0, 1.0);
    }
    if (from_start_shape)
      for (Eigen::Index k = 0; k < residual.rows(); ++k) {
        const double len = residual.row(k).norm();
        const double noise = (has_initial ? opt.track_landmark_noise_mm : opt.prior_landmark_noise_mm) / 10.0;
        residual.row(k) *= (len > noise ? 1.0 - (noise * noise) / (len * len) : 0.0) * gate[k];  // garrote
        moved[k] = len > noise && gate[k] > 0;
      }
    const RowMatrixXd correction = biharmonic_interpolate(tmesh, tmesh.vertex_count(), anchor_vertex, residual,
                                                          from_start_shape ? opt.track_decay_hops : 0.0);
    warped += correction;
    for (size_t k = 0; k < ti.size(); ++k) warped_lm.row(k) += correction.row(anchor_vertex[k]);
  }
  std::vector<NicpAnchor> anchors;
  for (size_t k = 0; k < ti.size(); ++k)
    anchors.push_back({anchor_vertex[k], warped_lm.row(k).transpose(), sl.row(k).transpose()});
  // Tracking: a landmark that did not clearly move holds the warped shape instead of its noisy
  // position; one that moved pulls to where it was marked (the warp shortened its offset). A
  // fitted prior is no measured surface: there every landmark pulls, which places it better.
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

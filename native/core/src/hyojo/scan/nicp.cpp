// Optimal-step non-rigid ICP: stages of falling stiffness, each a few match-and-solve iterations
// of one sparse least-squares system over the per-vertex affine transforms.
#include "hyojo/scan/nicp.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <variant>

#include "hyojo/error.hpp"
#include "hyojo/mesh/triangle_surface.hpp"
#include "kept_for_the_process.hpp"
#include "hyojo/scan/ldlt_rows.hpp"
#include "hyojo/scan/nested_dissection.hpp"
#include "hyojo/scan/single_threaded_blas.hpp"
#include "hyojo/scan/supernodal_cholesky.hpp"
#include "hyojo/scan/surface_warp.hpp"
#include "hyojo/units.hpp"

namespace hyojo::registration {

namespace {

template <typename T>
T stage_value(const std::vector<T>& v, size_t stage, const char* name) {
  if (v.empty()) throw Error(std::string("registration options: '") + name + "' is empty");
  return v[std::min(stage, v.size() - 1)];
}

void check_inputs(const Eigen::Ref<const RowMatrixXd>& T, const std::vector<NicpAnchor>& anchors, const NicpOptions& o,
                  double mm_per_unit) {
  if (T.rows() == 0) throw Error("template: no vertices");
  if (!T.allFinite()) throw Error("template: vertices are not finite");
  if (!(mm_per_unit > 0)) throw Error("registration: mm_per_unit must be positive");
  for (const auto& a : anchors)
    if (a.vertex < 0 || a.vertex >= T.rows() || !a.source.allFinite() || !a.target.allFinite())
      throw Error("registration: a landmark anchor is out of range or not finite");
  if (o.stiffness.empty()) throw Error("registration options: 'stiffness' is empty");
}

// The ordering and symbolic analysis depend only on the pattern, i.e. on the template, so the
// last few are kept for the process: every scan of a database, on whichever thread, and every
// stage share one. An analysis is read-only once made and METIS gives one order for one pattern,
// so sharing changes no result.
std::shared_ptr<const SupernodalAnalysis> shared_analysis(const Eigen::SparseMatrix<double>& A) {
  static KeptForTheProcess<SupernodalAnalysis> kept;  // a template and an artist's mesh's fit, say
  return kept.find_or_make([&](const SupernodalAnalysis& a) { return a.has_pattern_of(A); }, [&] {
    return std::make_shared<const SupernodalAnalysis>(analyse_supernodal(A, block_nested_dissection(A, 4)));
  });
}

// The normal equations keep one sparsity pattern for the whole run (a full 4x4 block per vertex,
// diagonal 4x4 blocks per edge), so the ordering and symbolic analysis are done once and each stage
// refactorises: by default a supernodal Cholesky in METIS's nested-dissection order of the vertex
// blocks, or Eigen's simplicial LDLT in AMD order (nested_dissection off).
class Solver {
 public:
  explicit Solver(bool nested_dissection) {
    if (!nested_dissection) solver_.emplace<AmdLDLT>();
  }
  void factorize(const std::vector<Eigen::Triplet<double>>& trips, Eigen::Index size) {
    A_.resize(size, size);
    A_.setFromTriplets(trips.begin(), trips.end());
    if (auto* s = std::get_if<SupernodalCholesky>(&solver_)) {
      if (!analysed_) s->use_analysis(shared_analysis(A_));
      try {
        s->factorize(A_);
      } catch (const Error& e) {
        throw Error(std::string("registration: the NICP system could not be factorised (") + e.what() + ")");
      }
    } else {
      auto& ldlt = std::get<AmdLDLT>(solver_);
      if (!analysed_) ldlt.analyzePattern(A_);
      ldlt.factorize(A_);
      if (ldlt.info() != Eigen::Success) throw Error("registration: the NICP system could not be factorised");
    }
    analysed_ = true;
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const {
    if (const auto* s = std::get_if<SupernodalCholesky>(&solver_)) return s->solve(B);
    return solve_rows(std::get<AmdLDLT>(solver_), B);
  }

 private:
  using SpMat = Eigen::SparseMatrix<double>;
  using AmdLDLT = Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>>;
  std::variant<SupernodalCholesky, AmdLDLT> solver_;
  SpMat A_;
  bool analysed_ = false;
};

// One run of the ICP. X (4n x 3) stacks the affine transforms: vertex i ends at [v_i^T 1] X_i.
class NonrigidIcp {
 public:
  NonrigidIcp(const Eigen::Ref<const RowMatrixXd>& T, const Mesh& template_topology, const TriangleSurface& scan,
              const std::vector<NicpAnchor>& anchors, const NicpOptions& o, double mm_per_unit,
              int data_vertex_count)
      : T_(T), n_(static_cast<int>(T.rows())), data_n_(data_vertex_count < 0 ? n_ : std::min(n_, data_vertex_count)),
        ttris_(triangles_of(template_topology, n_, "template")), edges_(mesh_edges(template_topology, n_)),
        scan_(scan), anchors_(anchors), o_(o), mm_per_unit_(mm_per_unit),
        cos_max_(std::cos(o.max_normal_angle_deg * M_PI / 180.0)), solver_(o.nested_dissection) {
    const double gamma = o.translation_weight / (mm_per_unit / kMillimetresPerCentimetre);
    g2_[3] = gamma * gamma;
    X_ = Eigen::MatrixXd::Zero(4 * n_, 3);
    for (int i = 0; i < n_; ++i) X_.block<3, 3>(4 * i, 0).setIdentity();
    r_.closest.resize(n_, 3);
    r_.triangle.assign(n_, -1);
    r_.vertex.assign(n_, -1);
    r_.barycentric.setZero(n_, 3);
    r_.matched.assign(n_, 0);
    w_.assign(n_, 0.0);
    target_.resize(n_, 3);
    normal_at_.assign(n_, Eigen::RowVector3d::Zero());
    trips_.reserve(static_cast<size_t>(16) * n_ + 16 * edges_.size());
  }

  NicpResult run(const ProgressFn& progress) {
    const size_t stages = o_.stiffness.size();
    for (size_t stage = 0; stage < stages; ++stage) {
      const double alpha = o_.stiffness[stage];
      const double beta = stage_value(o_.landmark_weight, stage, "landmark_weight");
      const double max_dist = stage_value(o_.max_distance_mm, stage, "max_distance_mm") / mm_per_unit_;
      for (int it = 0; it < std::max(1, o_.iterations_per_stage); ++it) {
        const double moved = iterate(it == 0 || o_.direct_solver, alpha, beta, max_dist);
        report(progress, (stage + (it + 1.0) / o_.iterations_per_stage) / stages, "non-rigid ICP");
        if (moved * mm_per_unit_ < o_.convergence_mm) break;
      }
    }
    r_.vertices = positions(X_);
    match(r_.vertices, stage_value(o_.max_distance_mm, stages - 1, "max_distance_mm") / mm_per_unit_);
    r_.anchors.resize(static_cast<Eigen::Index>(anchors_.size()), 3);
    for (size_t k = 0; k < anchors_.size(); ++k) {
      const int i = anchors_[k].vertex;
      r_.anchors.row(k) = anchors_[k].source.transpose() * X_.block<3, 3>(4 * i, 0) + X_.row(4 * i + 3);
    }
    return std::move(r_);
  }

 private:
  RowMatrixXd positions(const Eigen::MatrixXd& X) const {
    RowMatrixXd P(n_, 3);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n_; ++i) P.row(i) = T_.row(i) * X.block<3, 3>(4 * i, 0) + X.row(4 * i + 3);
    return P;
  }

  // One match, assemble, solve; returns how far the farthest vertex moved. The matrix depends
  // only on which vertices carry data (the template positions are fixed), so a stage keeps its
  // first matched set and one factorisation; a vertex that loses its match later in the stage is
  // held where it is instead.
  double iterate(bool refactor, double alpha, double beta, double max_dist) {
    const RowMatrixXd P = positions(X_);
    match(P, max_dist);
    if (refactor)
      for (int i = 0; i < n_; ++i) w_[i] = r_.matched[i] ? 1.0 : 0.0;
    update_targets(P);
    const Eigen::MatrixXd B = assemble(alpha, beta);
    if (refactor) solver_.factorize(trips_, 4 * n_);
    Eigen::MatrixXd Xn = solver_.solve(B);
    if (!Xn.allFinite()) throw Error("registration: the NICP solve diverged");
    const double moved = (positions(Xn) - P).rowwise().norm().maxCoeff();
    X_.swap(Xn);
    ++r_.iterations;
    return moved;
  }

  // The closest scan point of every vertex of P; a match counts when it is near enough, off the
  // scan's border and its normal agrees with the template's.
  void match(const RowMatrixXd& P, double max_dist) {
    const RowMatrixXd N = vertex_normals(P, ttris_);
    const double flip = plus_z_sign(N);
#pragma omp parallel for schedule(dynamic, 256)
    for (int i = 0; i < n_; ++i) {
      const Eigen::Vector3d p = P.row(i).transpose();
      const TriangleSurface::Hit h = scan_.closest(p, r_.vertex[i]);  // the template moved little since
      r_.closest.row(i) = h.point.transpose();
      r_.triangle[i] = h.triangle;
      r_.vertex[i] = h.vertex;
      normal_at_[i] = h.normal.transpose();
      r_.barycentric.row(i) = h.bary.transpose();
      bool ok = i < data_n_ && (h.point - p).norm() <= max_dist;
      if (ok && o_.reject_boundary && h.border) ok = false;
      if (ok && h.has_plane() && flip * N.row(i).dot(h.normal.transpose()) < cos_max_) ok = false;
      r_.matched[i] = ok ? 1 : 0;
    }
  }

  void update_targets(const RowMatrixXd& P) {
    for (int i = 0; i < n_; ++i) {
      if (!r_.matched[i]) {
        target_.row(i) = P.row(i);
      } else if (o_.point_to_plane && (r_.triangle[i] >= 0 || !normal_at_[i].isZero())) {
        // Only the normal offset pulls: the tangential position is left to the stiffness and
        // the landmarks, so vertices do not slide along the surface towards closest points.
        const Eigen::RowVector3d nq = normal_at_[i];
        target_.row(i) = P.row(i) + (r_.closest.row(i) - P.row(i)).dot(nq) * nq;
      } else {
        target_.row(i) = r_.closest.row(i);
      }
    }
  }

  // The normal equations' lower triangle into trips_ and their right-hand side: data, landmark
  // and stiffness terms, plus a tiny pull to the current X that keeps unmatched vertices defined.
  Eigen::MatrixXd assemble(double alpha, double beta) {
    constexpr double eps = 1e-8;
    trips_.clear();
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4 * n_, 3);
    std::vector<Eigen::Matrix4d> blocks(n_, Eigen::Matrix4d::Zero());
    for (int i = 0; i < n_; ++i) {
      if (w_[i] > 0) {
        Eigen::Vector4d v;
        v << T_.row(i).transpose(), 1.0;
        blocks[i] += w_[i] * v * v.transpose();
        B.block<4, 3>(4 * i, 0) += w_[i] * v * target_.row(i);
      }
      blocks[i].diagonal().array() += eps;
      B.block<4, 3>(4 * i, 0) += eps * X_.block<4, 3>(4 * i, 0);
    }
    for (const auto& a : anchors_) {
      Eigen::Vector4d v;
      v << a.source, 1.0;
      blocks[a.vertex] += beta * beta * v * v.transpose();
      B.block<4, 3>(4 * a.vertex, 0) += beta * beta * v * a.target.transpose();
    }
    const double a2 = alpha * alpha;
    for (const auto& [i, j] : edges_)
      for (int k = 0; k < 4; ++k) {
        const double g = a2 * g2_[k];
        blocks[i](k, k) += g;
        blocks[j](k, k) += g;
        trips_.emplace_back(4 * std::max(i, j) + k, 4 * std::min(i, j) + k, -g);
      }
    for (int i = 0; i < n_; ++i)
      for (int c = 0; c < 4; ++c)
        for (int rr = c; rr < 4; ++rr) trips_.emplace_back(4 * i + rr, 4 * i + c, blocks[i](rr, c));
    return B;
  }

  const Eigen::Ref<const RowMatrixXd>& T_;
  const int n_, data_n_;
  const std::vector<Eigen::Vector3i> ttris_;
  const std::vector<std::pair<int, int>> edges_;
  const TriangleSurface& scan_;
  const std::vector<NicpAnchor>& anchors_;
  const NicpOptions& o_;
  const double mm_per_unit_, cos_max_;
  double g2_[4] = {1, 1, 1, 1};  // stiffness of the x, y, z rows and the translation row (gamma^2)
  Solver solver_;
  Eigen::MatrixXd X_;
  NicpResult r_;
  std::vector<double> w_;
  RowMatrixXd target_;
  std::vector<Eigen::RowVector3d> normal_at_;
  std::vector<Eigen::Triplet<double>> trips_;
};

}  // namespace

NicpResult nonrigid_icp(const Eigen::Ref<const RowMatrixXd>& T, const Mesh& template_topology,
                        const Eigen::Ref<const RowMatrixXd>& S, const Mesh& scan_topology,
                        const std::vector<NicpAnchor>& anchors, const NicpOptions& o, double mm_per_unit,
                        int data_vertex_count, const ProgressFn& progress) {
  if (S.rows() == 0) throw Error("scan: no vertices");
  if (!S.allFinite()) throw Error("scan: vertices are not finite");
  check_inputs(T, anchors, o, mm_per_unit);  // before the scan's k-d tree is built
  const TriangleSurface scan(S, scan_topology, "scan");
  return nonrigid_icp(T, template_topology, scan, anchors, o, mm_per_unit, data_vertex_count, progress);
}

NicpResult nonrigid_icp(const Eigen::Ref<const RowMatrixXd>& T, const Mesh& template_topology,
                        const TriangleSurface& scan, const std::vector<NicpAnchor>& anchors, const NicpOptions& o,
                        double mm_per_unit, int data_vertex_count, const ProgressFn& progress) {
  check_inputs(T, anchors, o, mm_per_unit);
  const SingleThreadedBlas one_blas_thread;
  NonrigidIcp icp(T, template_topology, scan, anchors, o, mm_per_unit, data_vertex_count);
  return icp.run(progress);
}

}  // namespace hyojo::registration

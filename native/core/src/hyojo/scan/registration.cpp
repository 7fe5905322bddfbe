// Template-to-scan registration as a list of stages: frame, start shape, spline warp, surface
// warp, non-rigid ICP, colour sampling, report.
#include "hyojo/scan/registration.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <memory>
#include <omp.h>

#include "hyojo/error.hpp"
#include "hyojo/mesh/point_cloud_io.hpp"
#include "hyojo/mesh/triangle_surface.hpp"
#include "hyojo/scan/colour_sampling.hpp"
#include "hyojo/scan/frame.hpp"
#include "hyojo/scan/spline_warp.hpp"
#include "hyojo/scan/surface_warp.hpp"
#include "hyojo/scan/tracking.hpp"
#include "hyojo/units.hpp"

namespace hyojo::registration {

namespace {

// The work frame is in centimetres: option lengths in millimetres are divided by this.
constexpr double kMmPerWorkUnit = kMillimetresPerCentimetre;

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

void check_inputs(const Mesh& tmesh, const Landmarks& tlm, const Mesh& smesh, const Landmarks& slm,
                  const RegistrationOptions& opt) {
  if (opt.threads < 0) throw Error("registration options: 'threads' must be 0 (all cores) or more");
  if (opt.track_skip_stages < 0) throw Error("registration options: 'track_skip_stages' must be 0 or more");
  check_finite(tmesh.vertices, "template");
  check_finite(smesh.vertices, "scan");
  validate_landmarks(tlm, "template landmarks");
  validate_landmarks(slm, "scan landmarks");
  if (tmesh.vertex_count() == 0) throw Error("template: no vertices");
  if (smesh.vertex_count() == 0) throw Error("scan: no vertices");
  if (smesh.colors.rows() != 0 && smesh.colors.rows() != smesh.vertex_count())
    throw Error("scan: colors must have one row per vertex");
  if (smesh.face_count() <= 0) check_point_cloud(smesh, "the scan");
  if (opt.initial_vertices.rows() != 0) {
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
}

// What every stage reads: the inputs in the work frame.
struct Scene {
  const Mesh& tmesh;
  const Mesh& smesh;
  const RegistrationOptions& opt;
  WorkFrame frame;
  RowMatrixXd template_vertices, scan_vertices;  // work frame
  LandmarkPairs landmarks;
  bool tracking;  // from a start shape (the subject's registered neutral)
  // The scan as a closest-point surface, built once (k-d tree; a cloud's plane fits) and used by
  // every stage: the rigid alignment, the prior or blendshape fit, the gate and the ICP.
  std::unique_ptr<TriangleSurface> surface;
};

// The shape the warps and the ICP start from, and the rigid motion it was given.
struct StartShape {
  RowMatrixXd vertices;
  Similarity alignment;
  bool fitted = false;  // a start shape or a fitted prior, not the bare template
};

// Tracking: the start shape re-posed on the scan, then the template's blendshapes fitted on it.
StartShape tracked_start(const Scene& s, RegistrationResult& res, const ProgressFn& progress) {
  const RegistrationOptions& opt = s.opt;
  StartShape start{RowMatrixXd(opt.initial_vertices.cast<double>() * s.frame.work_per_normalized), {}, true};
  if (opt.align_initial) {
    report(progress, 0.01, "rigid alignment");
    const int rows = static_cast<int>(start.vertices.rows());
    const int data_n = opt.data_vertex_count < 0 ? rows : std::min(rows, opt.data_vertex_count);
    start.alignment =
        rigid_align(start.vertices, triangles_of(s.tmesh, s.tmesh.vertex_count(), "template"), *s.surface, data_n);
    start.vertices = start.alignment.apply_rows(start.vertices);
  }
  if (opt.expression_modes.rows() != 0) {
    report(progress, 0.015, "expression blendshapes");
    const ShapePriorFit fit = fit_blendshapes(opt.expression_modes, s.frame.template_to_work.then(start.alignment),
                                              start.vertices, s.tmesh, *s.surface, s.landmarks.vertex,
                                              s.landmarks.on_scan, opt.expression_prior_options, kMmPerWorkUnit,
                                              opt.data_vertex_count);
    start.vertices = fit.vertices;
    start.alignment = start.alignment.then(fit.pose);
    res.expression_weights = fit.weights;
  }
  return start;
}

// Without a start shape: the shape prior fitted to the scan, or the template itself.
StartShape untracked_start(const Scene& s, RegistrationResult& res, const ProgressFn& progress) {
  if (s.opt.shape_prior.empty()) return {s.template_vertices, {}, false};
  report(progress, 0.01, "shape prior");
  const ShapePriorFit fit = fit_shape_prior(s.opt.shape_prior.transformed(s.frame.template_to_work), s.tmesh,
                                            *s.surface, s.landmarks.vertex, s.landmarks.on_scan,
                                            s.opt.shape_prior_options, kMmPerWorkUnit, s.opt.data_vertex_count);
  res.shape_prior_weights = fit.weights;
  return {fit.vertices, {}, true};
}

// The spline warp (only on the bare template: a start shape already has the subject's form),
// then the surface warp of what is left at the landmarks. Returns the warped shape and which
// landmarks clearly moved.
WarpedShape warp(const Scene& s, const StartShape& start, std::vector<bool>& moved) {
  const RegistrationOptions& opt = s.opt;
  const LandmarkPairs& lm = s.landmarks;
  RowMatrixXd on_template = lm.on_template;
  if (start.fitted)  // each landmark keeps its offset from its vertex
    for (int k = 0; k < lm.size(); ++k)
      on_template.row(k) += start.vertices.row(lm.vertex[k]) - s.template_vertices.row(lm.vertex[k]);
  WarpedShape shape{start.vertices, on_template};
  if (opt.coarse_tps && !start.fitted)
    shape = spline_warp(start.vertices, on_template, lm.on_scan, opt.tps_regularization_mm / kMmPerWorkUnit, opt.surface_warp);
  if (!opt.surface_warp) return shape;
  RowMatrixXd offsets = lm.on_scan - shape.landmarks;
  moved.assign(lm.size(), true);
  // While tracking, a landmark where the scan's surface did not move keeps the start shape
  // whatever its marked position says (that offset is marking noise).
  std::vector<double> gate(lm.size(), 1.0);
  if (s.tracking && opt.track_static_surface_mm > 0)
    gate = static_surface_gate(start.vertices, *s.surface, lm.vertex, opt.track_static_surface_mm / kMmPerWorkUnit);
  if (start.fitted)
    moved = garrote(offsets, (s.tracking ? opt.track_landmark_noise_mm : opt.prior_landmark_noise_mm) / kMmPerWorkUnit, gate);
  add_surface_warp(s.tmesh, lm.vertex, offsets, start.fitted ? opt.track_decay_hops : 0.0, shape);
  return shape;
}

// Each landmark pulls its vertex to the scan's landmark. While tracking, one that did not clearly
// move holds the warped shape instead of its noisy position; one that moved pulls to where it was
// marked (the warp shortened its offset). A fitted prior is no measured surface: there every
// landmark pulls, which places it better.
std::vector<NicpAnchor> icp_anchors(const Scene& s, const WarpedShape& shape, const std::vector<bool>& moved) {
  std::vector<NicpAnchor> anchors;
  for (int k = 0; k < s.landmarks.size(); ++k)
    anchors.push_back({s.landmarks.vertex[k], shape.landmarks.row(k).transpose(),
                       s.landmarks.on_scan.row(k).transpose()});
  if (s.tracking && s.opt.surface_warp)
    for (int k = 0; k < s.landmarks.size(); ++k)
      if (!moved[k]) anchors[k].target = shape.landmarks.row(k).transpose();
  return anchors;
}

// The ICP's options without their first `skip` stages (each schedule keeps at least its last value).
NicpOptions later_stages(NicpOptions o, int skip) {
  auto drop = [skip](auto& schedule) {
    const auto keep = std::max<std::ptrdiff_t>(1, static_cast<std::ptrdiff_t>(schedule.size()) - skip);
    schedule.erase(schedule.begin(), schedule.end() - std::min<std::ptrdiff_t>(keep, schedule.size()));
  };
  drop(o.stiffness);
  drop(o.landmark_weight);
  drop(o.max_distance_mm);
  return o;
}

// Distances of the result to the scan and to the scan's landmarks, in millimetres.
RegistrationReport measure(const NicpResult& nr, const RowMatrixXd& scan_landmarks) {
  RegistrationReport rep;
  const Eigen::Index n = nr.vertices.rows();
  std::vector<double> dist;
  for (Eigen::Index i = 0; i < n; ++i)
    if (nr.matched[i]) dist.push_back((nr.vertices.row(i) - nr.closest.row(i)).norm() * kMmPerWorkUnit);
  rep.matched_count = static_cast<int>(dist.size());
  rep.unmatched_fraction = 1.0 - static_cast<double>(dist.size()) / n;
  double sum = 0;
  for (double d : dist) sum += d;
  rep.mean_distance_mm = dist.empty() ? 0 : sum / dist.size();
  rep.p95_distance_mm = percentile(dist, 0.95);
  rep.landmark_count = static_cast<int>(scan_landmarks.rows());
  double lsum = 0, lmax = 0;
  for (Eigen::Index k = 0; k < scan_landmarks.rows(); ++k) {
    const double d = (nr.anchors.row(k) - scan_landmarks.row(k)).norm() * kMmPerWorkUnit;
    lsum += d;
    lmax = std::max(lmax, d);
  }
  rep.landmark_mean_mm = lsum / scan_landmarks.rows();
  rep.landmark_max_mm = lmax;
  rep.iterations = nr.iterations;
  return rep;
}

void check_matched(const RegistrationReport& rep, const RegistrationOptions& opt) {
  if (rep.matched_count == 0 || rep.unmatched_fraction > opt.max_unmatched_fraction) {
    char numbers[200];
    std::snprintf(numbers, sizeof numbers, "%.1f%% of the template found no scan surface (at most %.1f%% may), "
                  "mean distance %.2f mm, landmarks %.2f mm", 100 * rep.unmatched_fraction,
                  100 * opt.max_unmatched_fraction, rep.mean_distance_mm, rep.landmark_mean_mm);
    throw Error(std::string("registration failed: ") + numbers +
                "; check that the landmarks belong to this scan and their units");
  }
}

}  // namespace

RegistrationResult register_scan(const Mesh& tmesh, const Landmarks& tlm, const Mesh& smesh, const Landmarks& slm,
                                 const RegistrationOptions& opt, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  check_inputs(tmesh, tlm, smesh, slm, opt);
  const ScopedOmpThreads threads(opt.threads);
  Scene s{tmesh, smesh, opt, work_frame(tlm, slm, opt.template_units, opt.scan_units, opt.scale_to_ipd), {}, {}, {},
          opt.initial_vertices.rows() != 0, nullptr};
  s.template_vertices = s.frame.template_to_work.apply_rows(tmesh.vertices.cast<double>());
  s.scan_vertices = s.frame.scan_to_work.apply_rows(smesh.vertices.cast<double>());
  s.landmarks = pair_landmarks(tlm, slm, s.frame, s.template_vertices, opt.ignore_landmarks);
  s.surface = std::make_unique<TriangleSurface>(s.scan_vertices, smesh, "scan");

  RegistrationResult res;
  const StartShape start = s.tracking ? tracked_start(s, res, progress) : untracked_start(s, res, progress);
  report(progress, 0.02, "coarse warp");
  std::vector<bool> moved;
  const WarpedShape warped = warp(s, start, moved);
  const ProgressFn sub = progress ? ProgressFn([&](double f, const std::string& w) { progress(0.05 + 0.9 * f, w); })
                                  : ProgressFn();
  const NicpOptions nicp = s.tracking ? later_stages(opt.nicp, opt.track_skip_stages) : opt.nicp;
  const NicpResult nr = nonrigid_icp(warped.vertices, tmesh, *s.surface, icp_anchors(s, warped, moved), nicp,
                                     kMmPerWorkUnit, opt.data_vertex_count, sub);
  if (smesh.colors.rows() == smesh.vertex_count())
    res.colors = sample_colours(smesh, nr.triangle, nr.barycentric, nr.vertex);

  const RowMatrixXd normalized = nr.vertices / s.frame.work_per_normalized;
  res.vertices_normalized = normalized.cast<float>();
  res.vertices_scan = s.frame.scan_to_normalized.inverse().apply_rows(normalized).cast<float>();
  res.matched = nr.matched;
  res.scan_to_normalized = s.frame.scan_to_normalized;
  res.template_to_normalized = s.frame.template_to_normalized;
  res.initial_alignment = start.alignment;
  res.initial_alignment.t /= s.frame.work_per_normalized;  // work frame -> the scan's normalised units
  res.report = measure(nr, s.landmarks.on_scan);
  check_matched(res.report, opt);
  res.report.template_units = s.frame.template_units;
  res.report.scan_units = s.frame.scan_units;
  res.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(progress, 1.0, "done");
  return res;
}

}  // namespace hyojo::registration

// register_scan end to end on synthetic surfaces: bad input, start shapes, tracking, priors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hyojo/error.hpp"
#include "hyojo/scan/registration.hpp"

#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

TEST(RegisterScan, BadInputNamesTheFault) {
  const Mesh tmpl = sphere(8, 16);
  Landmarks lm = face_landmarks();
  Landmarks missing = lm;
  missing.names[missing.find("pupil_left")] = "x";
  try {
    register_scan(tmpl, lm, tmpl, missing);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pupil_left"), std::string::npos) << e.what();
  }
  Mesh nan = tmpl;
  nan.vertices(3, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(register_scan(tmpl, lm, nan, lm), Error);
  Landmarks coincident = lm;
  coincident.points.row(coincident.find("pupil_right")) = coincident.points.row(coincident.find("pupil_left"));
  EXPECT_THROW(register_scan(tmpl, lm, tmpl, coincident), Error);
}

TEST(RegisterScan, InitialVerticesReplaceTheTemplate) {
  Mesh tmpl = sphere(16, 32);
  tmpl.vertices *= 11.f;  // about face-sized, in cm, so the landmarks lie near the surface
  const Landmarks lm = face_landmarks();
  RegistrationOptions o;
  o.nicp.stiffness = {50, 10};
  o.nicp.iterations_per_stage = 2;
  o.nicp.max_normal_angle_deg = 80;
  const RegistrationResult a = register_scan(tmpl, lm, tmpl, lm, o);
  // The template itself, given in the scan's normalised frame, is the default start.
  RegistrationOptions same = o;
  same.initial_vertices = a.template_to_normalized.apply_rows(tmpl.vertices.cast<double>()).cast<float>();
  const RegistrationResult b = register_scan(tmpl, lm, tmpl, lm, same);
  EXPECT_LT((a.vertices_scan - b.vertices_scan).cwiseAbs().maxCoeff(), 1e-3f);
  // Starting from a previous result keeps the fit.
  RegistrationOptions from = o;
  from.initial_vertices = a.vertices_normalized;
  const RegistrationResult c = register_scan(tmpl, lm, tmpl, lm, from);
  EXPECT_LT(c.report.mean_distance_mm, a.report.mean_distance_mm + 0.05);
  EXPECT_LT((a.vertices_scan - c.vertices_scan).rowwise().norm().maxCoeff(), 0.1f);
  RegistrationOptions bad = o;
  bad.initial_vertices = a.vertices_normalized.topRows(5);
  try {
    register_scan(tmpl, lm, tmpl, lm, bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("initial_vertices"), std::string::npos) << e.what();
  }
}

TEST(RegisterScan, TrackingRecoversTheScansRigidMotion) {
  // The start shape is the template turned by 3 degrees in the scan's landmark frame (as when the
  // neutral's noisy landmarks gave it another frame): aligning it on the surface undoes the turn.
  Mesh tmpl = sphere(32, 64, Eigen::Vector3d(1.15, 0.85, 1.0));
  tmpl.vertices *= 11.f;
  const Landmarks lm = face_landmarks();
  const Eigen::Matrix3d turn = rotation(0.02, 0.045, -0.01);
  RegistrationOptions o;
  o.nicp.stiffness = {50, 20};
  o.nicp.iterations_per_stage = 2;
  o.nicp.max_normal_angle_deg = 80;
  const Similarity frame = normalization_transform(lm, "landmarks");
  o.initial_vertices = (frame.apply_rows(tmpl.vertices.cast<double>()) * turn).cast<float>();  // rows: R^T
  const RegistrationResult r = register_scan(tmpl, lm, tmpl, lm, o);
  EXPECT_LT(Eigen::AngleAxisd(r.initial_alignment.R * turn.transpose()).angle(), 0.1 * M_PI / 180)
      << r.initial_alignment.R;
  // Every vertex lands on its own position, not just somewhere on the surface.
  EXPECT_LT((r.vertices_scan - tmpl.vertices).rowwise().norm().maxCoeff(), 0.05f);  // 0.5 mm
  RegistrationOptions off = o;
  off.align_initial = false;
  const RegistrationResult u = register_scan(tmpl, lm, tmpl, lm, off);
  EXPECT_GT((u.vertices_scan - tmpl.vertices).rowwise().norm().maxCoeff(), 0.2f);
}

TEST(RegisterScan, OneThreadGivesTheSameBitsAsTwo) {
  // The tracking path (robust rigid alignment, surface warp, ICP) sums over the vertices in
  // parallel; the sums must not depend on how the work was shared.
  Mesh tmpl = sphere(32, 64, Eigen::Vector3d(1.15, 0.85, 1.0));
  tmpl.vertices *= 11.f;
  const Landmarks lm = face_landmarks();
  RegistrationOptions o;
  o.nicp.stiffness = {50, 20};
  o.nicp.iterations_per_stage = 2;
  o.nicp.max_normal_angle_deg = 80;
  const Similarity frame = normalization_transform(lm, "landmarks");
  o.initial_vertices = (frame.apply_rows(tmpl.vertices.cast<double>()) * rotation(0.02, 0.045, -0.01)).cast<float>();
  o.threads = 1;
  const RegistrationResult one = register_scan(tmpl, lm, tmpl, lm, o);
  o.threads = 2;
  const RegistrationResult two = register_scan(tmpl, lm, tmpl, lm, o);
  EXPECT_TRUE(one.vertices_scan == two.vertices_scan);
  EXPECT_TRUE(one.initial_alignment.R == two.initial_alignment.R);
  o.threads = -1;
  EXPECT_THROW(register_scan(tmpl, lm, tmpl, lm, o), Error);
}

TEST(RegisterScan, TrackingCanLeaveOutTheStiffestStages) {
  Mesh tmpl = sphere(24, 48, Eigen::Vector3d(1.15, 0.85, 1.0));
  tmpl.vertices *= 11.f;
  const Landmarks lm = face_landmarks();
  RegistrationOptions o;
  o.nicp.max_normal_angle_deg = 80;
  o.nicp.iterations_per_stage = 1;
  o.nicp.convergence_mm = 0;  // every stage runs all its iterations
  o.initial_vertices = normalization_transform(lm, "landmarks").apply_rows(tmpl.vertices.cast<double>()).cast<float>();
  EXPECT_EQ(register_scan(tmpl, lm, tmpl, lm, o).report.iterations, 6);
  o.track_skip_stages = 4;
  EXPECT_EQ(register_scan(tmpl, lm, tmpl, lm, o).report.iterations, 2);
  o.track_skip_stages = 10;  // the last stage always stays
  EXPECT_EQ(register_scan(tmpl, lm, tmpl, lm, o).report.iterations, 1);
  o.track_skip_stages = -1;
  EXPECT_THROW(register_scan(tmpl, lm, tmpl, lm, o), Error);
}

TEST(RegisterScan, TrackingIgnoresLandmarkNoiseWhereTheSurfaceDidNotMove) {
  // The scan is the start shape itself, but four of its landmarks were marked 2.5 mm off: where
  // the surface did not move, those offsets are noise and must not warp the shape.
  Mesh tmpl = sphere(32, 64, Eigen::Vector3d(1.15, 0.85, 1.0));
  tmpl.vertices *= 11.f;
  const Landmarks lm = face_landmarks();
  Landmarks marked = lm;
  for (const char* name : {"lm30", "lm48", "lm54", "lm08"})
    marked.points.row(marked.find(name)) += Eigen::RowVector3f(0.25f, 0.1f, 0.f);
  RegistrationOptions o;
  o.nicp.stiffness = {50, 20, 10};
  o.nicp.iterations_per_stage = 2;
  o.nicp.max_normal_angle_deg = 80;
  o.initial_vertices = normalization_transform(lm, "landmarks").apply_rows(tmpl.vertices.cast<double>()).cast<float>();
  const RegistrationResult gated = register_scan(tmpl, lm, tmpl, marked, o);
  EXPECT_LT((gated.vertices_scan - tmpl.vertices).rowwise().norm().maxCoeff(), 0.03f);  // 0.3 mm
  RegistrationOptions off = o;
  off.track_static_surface_mm = 0;
  const RegistrationResult ungated = register_scan(tmpl, lm, tmpl, marked, off);
  EXPECT_GT((ungated.vertices_scan - tmpl.vertices).rowwise().norm().maxCoeff(), 0.08f);
}

TEST(RegisterScan, TrackingFitsBlendshapesFirst) {
  // The scan is the start shape (an ellipsoid, cm) whose lower front slid down along itself, where
  // the geometry cannot see it (like skin over an opening jaw), plus a bump on the front; both
  // are blendshapes of the template. Fitted first, they put every vertex back where it went;
  // without them only the landmarks say anything about the slide.
  const Mesh tmpl = ellipsoid(32, 64);
  Mesh scan = ellipsoid(47, 91);  // another topology
  const Landmarks lm = landmarks_on_ellipsoid();
  auto slide = [](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    const Eigen::Vector3d n = p.cwiseQuotient(kRadii.cwiseProduct(kRadii)).normalized(), down = -Eigen::Vector3d::UnitY();
    return 0.3 * std::exp(-(p - Eigen::Vector3d(0, -6, 9)).squaredNorm() / 20.0) * (down - down.dot(n) * n);
  };
  const Eigen::Vector2d w(1.2, 0.7);
  auto deform = [&](RowMatrixX3f V) {
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const Eigen::Vector3d p = V.row(i).transpose().cast<double>();
      V.row(i) = (p + w[0] * slide(p) + w[1] * front_bump(p)).transpose().cast<float>();
    }
    return V;
  };
  scan.vertices = deform(scan.vertices);
  Landmarks moved = lm;
  moved.points = deform(lm.points);
  const RowMatrixX3f truth = deform(tmpl.vertices);

  RegistrationOptions o;
  o.nicp.max_normal_angle_deg = 80;
  o.initial_vertices = normalization_transform(lm, "landmarks").apply_rows(tmpl.vertices.cast<double>()).cast<float>();
  const RegistrationResult plain = register_scan(tmpl, lm, scan, moved, o);
  // Only the landmarks see the slide, and they are exact here: a weak prior on the weights.
  o.expression_prior_options.prior_weight = 0.01;
  o.expression_modes.resize(2, 3 * tmpl.vertex_count());
  for (int i = 0; i < tmpl.vertex_count(); ++i) {
    const Eigen::Vector3d p = tmpl.vertices.row(i).transpose().cast<double>();
    o.expression_modes.row(0).segment<3>(3 * i) = slide(p).transpose();
    o.expression_modes.row(1).segment<3>(3 * i) = front_bump(p).transpose();
  }
  const RegistrationResult fitted = register_scan(tmpl, lm, scan, moved, o);
  ASSERT_EQ(fitted.expression_weights.size(), 2);
  // The bump shows on the surface; the slide shares its landmarks with the pose, so only its sign
  // and rough size are pinned down (the ICP after the fit does the rest).
  EXPECT_NEAR(fitted.expression_weights[1], w[1], 0.1) << fitted.expression_weights.transpose();
  EXPECT_GT(fitted.expression_weights[0], 0.5 * w[0]) << fitted.expression_weights.transpose();
  const double fitted_error = (fitted.vertices_scan - truth).rowwise().norm().mean();
  const double plain_error = (plain.vertices_scan - truth).rowwise().norm().mean();
  EXPECT_LT(fitted_error, 0.02) << fitted_error;  // 0.2 mm
  EXPECT_GT(plain_error, 3 * fitted_error) << plain_error;
  EXPECT_EQ(plain.expression_weights.size(), 0);
  o.expression_modes.conservativeResize(2, 30);
  EXPECT_THROW(register_scan(tmpl, lm, scan, moved, o), Error);
}

TEST(RegisterScan, AFittedPriorIsNotWarpedByLandmarkNoise) {
  // The scan is the template (an ellipsoid, cm) with a bump that the shape prior has as its one
  // mode, and four landmarks marked 2.2 mm off. The fitted prior already has the scan's shape, so
  // those offsets are noise: the garrote keeps them from warping it.
  const Mesh tmpl = ellipsoid(32, 64);
  Mesh scan = ellipsoid(47, 91);  // another topology
  auto deform = [&](RowMatrixX3f V) {
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const Eigen::Vector3d p = V.row(i).transpose().cast<double>();
      V.row(i) = (p + 0.7 * front_bump(p)).transpose().cast<float>();
    }
    return V;
  };
  const Landmarks lm = landmarks_on_ellipsoid();
  scan.vertices = deform(scan.vertices);
  Landmarks marked = lm;
  marked.points = deform(lm.points);
  for (const char* name : {"lm30", "lm48", "lm54", "lm08"})
    marked.points.row(marked.find(name)) += Eigen::RowVector3f(0.2f, 0.1f, 0.f);
  const RowMatrixX3f truth = deform(tmpl.vertices);

  RegistrationOptions o;
  o.nicp.max_normal_angle_deg = 80;
  o.shape_prior.mean = tmpl.vertices.cast<double>();
  o.shape_prior.modes.resize(1, 3 * tmpl.vertex_count());
  for (int i = 0; i < tmpl.vertex_count(); ++i)
    o.shape_prior.modes.row(0).segment<3>(3 * i) = front_bump(tmpl.vertices.row(i).transpose().cast<double>()).transpose();
  const RegistrationResult kept = register_scan(tmpl, lm, scan, marked, o);
  ASSERT_EQ(kept.shape_prior_weights.size(), 1);
  EXPECT_NEAR(kept.shape_prior_weights[0], 0.7, 0.1);
  RegistrationOptions warped = o;
  warped.prior_landmark_noise_mm = 0;  // every offset warps the fitted shape
  const RegistrationResult noisy = register_scan(tmpl, lm, scan, marked, warped);
  const double kept_error = (kept.vertices_scan - truth).rowwise().norm().mean();
  const double noisy_error = (noisy.vertices_scan - truth).rowwise().norm().mean();
  EXPECT_LT(kept_error, 0.6 * noisy_error) << kept_error << " " << noisy_error;  // measured 0.05 / 0.12 cm
}

TEST(RegisterScan, AScanWithNothingNearTheTemplateIsAFailureWithItsNumbers) {
  // The scan's surface lies a metre from where its landmarks put the template: nothing matches.
  const Mesh tmpl = sphere(8, 16);
  const Landmarks lm = face_landmarks();
  Mesh far = tmpl;
  far.vertices.col(0).array() += 100.f;
  try {
    register_scan(tmpl, lm, far, lm);
    FAIL() << "a registration with nothing matched was returned";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("registration failed: 100.0% of the template found no scan surface"),
              std::string::npos) << e.what();
  }
}

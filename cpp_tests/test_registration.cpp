// Registration core: landmark readers, the landmark frame, the thin-plate spline and non-rigid ICP.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "hyojo/error.hpp"
#include "hyojo/registration/registration.hpp"
#include "hyojo/registration/surface_warp.hpp"

using namespace hyojo;
using namespace hyojo::registration;

namespace {

Landmarks face_landmarks() {
  Landmarks lm;
  lm.names = {"pupil_right", "pupil_left", "glabella", "subnasale", "lm30", "lm48", "lm54", "lm08"};
  lm.points.resize(8, 3);
  lm.points << -3.2f, 3.0f, 9.0f, 3.2f, 3.0f, 9.0f, 0.0f, 4.0f, 11.0f, 0.0f, -1.5f, 11.5f, 0.0f, 0.5f, 13.0f,
      -2.5f, -4.0f, 10.0f, 2.5f, -4.0f, 10.0f, 0.0f, -8.0f, 9.0f;
  lm.units = "cm";
  return lm;
}

Eigen::Matrix3d rotation(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A UV sphere (quads + triangle caps) of radius 1 centred at the origin.
Mesh sphere(int rings, int segments, const Eigen::Vector3d& radii = Eigen::Vector3d::Ones()) {
  Mesh m;
  std::vector<Eigen::Vector3f> v;
  v.emplace_back(0.f, static_cast<float>(radii.y()), 0.f);
  for (int r = 1; r < rings; ++r) {
    const double th = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * M_PI * s / segments;
      v.emplace_back(static_cast<float>(radii.x() * std::sin(th) * std::cos(ph)),
                     static_cast<float>(radii.y() * std::cos(th)),
                     static_cast<float>(radii.z() * std::sin(th) * std::sin(ph)));
    }
  }
  v.emplace_back(0.f, static_cast<float>(-radii.y()), 0.f);
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(i) = v[i].transpose();
  auto id = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  auto add = [&](std::initializer_list<int> f) {
    for (int i : f) m.face_indices.push_back(i);
    m.face_offsets.push_back(static_cast<int>(m.face_indices.size()));
  };
  const int last = static_cast<int>(v.size()) - 1;
  for (int s = 0; s < segments; ++s) add({0, id(1, s + 1), id(1, s)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) add({id(r, s), id(r, s + 1), id(r + 1, s + 1), id(r + 1, s)});
  for (int s = 0; s < segments; ++s) add({last, id(rings - 1, s), id(rings - 1, s + 1)});
  return m;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(HYOJO_TEST_TMPDIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(Landmarks, ReadsJsonPpAndCsv) {
  const auto json = write_temp("lm_test.landmarks.json",
                               "{\"units\": \"mm\",\n \"points\": {\n  \"pupil_right\": [-32, 30, 90],\n"
                               "  \"pupil_left\": [32.0, 30, 9e1], \"glabella\": [0, 40, 110]}}");
  const Landmarks a = read_landmarks(json);
  ASSERT_EQ(a.size(), 3);
  EXPECT_EQ(a.units, "mm");
  EXPECT_TRUE(a.units_declared);
  EXPECT_FLOAT_EQ(a.points(a.find("pupil_left"), 2), 90.f);

  const auto pp = write_temp("lm_test.pp",
                             "<!DOCTYPE PickedPoints>\n<PickedPoints>\n <point x=\"-3.2\" y=\"3\" z=\"9\" "
                             "active=\"1\" name=\"pupil_right\"/>\n <point name=\"pupil_left\" x=\"3.2\" y=\"3\" "
                             "z=\"9\"/>\n <point x=\"1\" y=\"1\" z=\"1\" active=\"0\" name=\"off\"/>\n</PickedPoints>\n");
  const Landmarks b = read_landmarks(pp);
  ASSERT_EQ(b.size(), 2);
  EXPECT_EQ(b.units, "cm");
  EXPECT_FALSE(b.units_declared);

  const auto csv = write_temp("lm_test.csv", "name,x,y,z\npupil_right,-31,30,90\npupil_left,31,30,90\n");
  const Landmarks c = read_landmarks(csv);
  EXPECT_EQ(c.units, "mm");
  EXPECT_EQ(c.names[1], "pupil_left");
}

TEST(Landmarks, BadFilesNameTheProblem) {
  const auto nan = write_temp("lm_nan.csv", "pupil_right,nan,0,0\npupil_left,3,0,0\n");
  try {
    read_landmarks(nan);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pupil_right"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_landmarks(write_temp("lm_dup.csv", "a,0,0,0\na,1,1,1\n")), Error);
  EXPECT_THROW(read_landmarks(write_temp("lm_bad.json", "{\"points\": {\"a\": [1, 2]}}")), Error);
  EXPECT_THROW(read_landmarks(std::string(HYOJO_TEST_TMPDIR) + "/no_such.json"), Error);
  // No units and no pupils: the units cannot be detected.
  EXPECT_THROW(read_landmarks(write_temp("lm_nopupil.csv", "a,0,0,0\n")), Error);
}

TEST(Normalization, RecoversKnownRotations) {
  const Landmarks base = face_landmarks();
  const Similarity N0 = normalization_transform(base, "base");
  // The frame: pupils on x (left at +x), glabella at 0, subnasale straight below.
  const Eigen::Vector3d g = N0.apply(base.point("glabella", "")), sn = N0.apply(base.point("subnasale", ""));
  const Eigen::Vector3d pr = N0.apply(base.point("pupil_right", "")), pl = N0.apply(base.point("pupil_left", ""));
  EXPECT_LT(g.norm(), 1e-6);
  EXPECT_NEAR(pr.y(), pl.y(), 1e-6);
  EXPECT_NEAR(pr.z(), pl.z(), 1e-6);
  EXPECT_GT(pl.x(), pr.x());
  EXPECT_NEAR(sn.x(), 0, 1e-6);
  EXPECT_NEAR(sn.z(), 0, 1e-6);
  EXPECT_LT(sn.y(), 0);
  for (const auto& angles : {Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(-1.2, 0.7, 2.5), Eigen::Vector3d(3.0, 0, 0)}) {
    const Eigen::Matrix3d R = rotation(angles.x(), angles.y(), angles.z());
    const Eigen::Vector3d t(4.0, -7.0, 2.5);
    Landmarks moved = base;
    for (int i = 0; i < moved.size(); ++i)
      moved.points.row(i) = (R * base.points.row(i).transpose().cast<double>() + t).transpose().cast<float>();
    const Similarity N = normalization_transform(moved, "moved");
    // N after the known motion equals N0: R_N R = R_N0.
    EXPECT_LT((N.R * R - N0.R).norm(), 1e-5);
    for (int i = 0; i < base.size(); ++i) {
      const Eigen::Vector3d a = N.apply(Eigen::Vector3d(moved.points.row(i).transpose().cast<double>()));
      const Eigen::Vector3d b = N0.apply(Eigen::Vector3d(base.points.row(i).transpose().cast<double>()));
      EXPECT_LT((a - b).norm(), 1e-5);
    }
    const Similarity back = N.then(N.inverse());
    EXPECT_LT((back.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  }
  const Similarity scaled = normalization_transform(base, "base", 1.0);
  EXPECT_NEAR((scaled.apply(base.point("pupil_left", "")) - scaled.apply(base.point("pupil_right", ""))).norm(), 1.0, 1e-9);
}

TEST(Normalization, BadLandmarksThrow) {
  Landmarks lm = face_landmarks();
  lm.points.row(lm.find("pupil_left")) = lm.points.row(lm.find("pupil_right"));
  EXPECT_THROW(normalization_transform(lm, "coincident"), Error);
  Landmarks missing = face_landmarks();
  missing.names[missing.find("subnasale")] = "other";
  try {
    normalization_transform(missing, "scan.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("subnasale"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("scan.json"), std::string::npos);
  }
  Landmarks nan = face_landmarks();
  nan.points(nan.find("glabella"), 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(normalization_transform(nan, "nan"), Error);
  EXPECT_THROW(validate_landmarks(nan, "nan"), Error);
}

TEST(ThinPlateSpline, PutsLandmarksOnTargets) {
  const Landmarks lm = face_landmarks();
  const RowMatrixXd src = lm.points.cast<double>();
  RowMatrixXd dst = src;
  for (Eigen::Index i = 0; i < dst.rows(); ++i)
    dst.row(i) += Eigen::RowVector3d(0.3 * std::sin(i), 0.2 * std::cos(2.0 * i), 0.1 * i);
  const ThinPlateSpline tps = fit_tps(src, dst, 0.0, "tps");
  EXPECT_LT((tps.apply(src) - dst).cwiseAbs().maxCoeff(), 1e-8);
  // An affine map is reproduced exactly everywhere.
  const Eigen::Matrix3d A = rotation(0.1, 0.2, 0.3) * 1.1;
  const RowMatrixXd affine = (src * A.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
  const ThinPlateSpline a = fit_tps(src, affine, 0.0, "affine");
  const RowMatrixXd probe = RowMatrixXd::Random(20, 3) * 5;
  const RowMatrixXd expect = (probe * A.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
  EXPECT_LT((a.apply(probe) - expect).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_THROW(fit_tps(src.topRows(3), dst.topRows(3), 0.0, "few"), Error);
  RowMatrixXd flat = src;
  flat.col(2).setZero();
  EXPECT_THROW(fit_tps(flat, dst, 0.0, "flat"), Error);
}

TEST(NonrigidIcp, SphereToEllipsoidConverges) {
  const Mesh tmpl = sphere(24, 48);
  const Eigen::Vector3d radii(1.3, 0.8, 1.1);
  const Mesh target = sphere(60, 120, radii);
  // Anchors at the six poles keep the correspondence from sliding.
  std::vector<NicpAnchor> anchors;
  const Eigen::Vector3d dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& d : dirs) {
    Eigen::Index best = 0;
    (tmpl.vertices.cast<double>().rowwise() - d.transpose()).rowwise().squaredNorm().minCoeff(&best);
    const Eigen::Vector3d src = tmpl.vertices.row(best).transpose().cast<double>();
    anchors.push_back({static_cast<int>(best), src, src.cwiseProduct(radii)});
  }
  NicpOptions o;
  o.max_distance_mm = {5, 3, 2, 1, 1, 1};  // units below are "cm"-like: mm_per_unit = 10
  o.max_normal_angle_deg = 80;
  o.reject_boundary = false;
  const NicpResult r = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, target.vertices.cast<double>(), target,
                                    anchors, o, 10.0);
  // Distance of each vertex to the ellipsoid (through the implicit function, to first order).
  double worst = 0, mean = 0;
  for (Eigen::Index i = 0; i < r.vertices.rows(); ++i) {
    const Eigen::Vector3d p = r.vertices.row(i).transpose();
    const double f = p.cwiseQuotient(radii).norm();
    const double d = std::abs(f - 1.0) / p.cwiseQuotient(radii.cwiseProduct(radii)).norm() * f;
    worst = std::max(worst, d);
    mean += d;
  }
  mean /= r.vertices.rows();
  EXPECT_LT(mean, 0.005);
  EXPECT_LT(worst, 0.03);
  EXPECT_GT(std::count(r.matched.begin(), r.matched.end(), 1), 0.95 * r.vertices.rows());
}

TEST(NonrigidIcp, NestedDissectionGivesTheSameFitAsAmd) {
  const Mesh tmpl = sphere(24, 48);
  const Eigen::Vector3d radii(1.3, 0.8, 1.1);
  const Mesh target = sphere(60, 120, radii);
  std::vector<NicpAnchor> anchors;
  for (int i : {0, 200, 500}) {
    const Eigen::Vector3d src = tmpl.vertices.row(i).transpose().cast<double>();
    anchors.push_back({i, src, src.cwiseProduct(radii)});
  }
  NicpOptions o;
  o.max_distance_mm = {5, 3, 2, 1, 1, 1};
  o.max_normal_angle_deg = 80;
  o.reject_boundary = false;
  const NicpResult nd = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, target.vertices.cast<double>(), target,
                                     anchors, o, 10.0);
  o.nested_dissection = false;
  const NicpResult amd = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, target.vertices.cast<double>(), target,
                                      anchors, o, 10.0);
  EXPECT_EQ(nd.iterations, amd.iterations);
  EXPECT_LT((nd.vertices - amd.vertices).cwiseAbs().maxCoeff(), 1e-6);
}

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

TEST(SurfaceWarp, SeparatesWhatTouchesOnlyInSpace) {
  // A 21 x 21 grid cut along its middle row (two sheets 1e-3 apart, like closed lips): values
  // pulling the two edges apart must not leak across the cut, and the field fades with decay.
  Mesh m;
  const int w = 21, h = 11;
  std::vector<Eigen::Vector3f> v;
  for (int sheet = 0; sheet < 2; ++sheet)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        v.emplace_back(static_cast<float>(x), sheet == 0 ? static_cast<float>(y - h + 1) - 1e-3f
                                                         : static_cast<float>(y), 0.f);
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(i) = v[i].transpose();
  auto id = [&](int sheet, int x, int y) { return sheet * w * h + y * w + x; };
  for (int sheet = 0; sheet < 2; ++sheet)
    for (int y = 0; y + 1 < h; ++y)
      for (int x = 0; x + 1 < w; ++x) {
        for (int i : {id(sheet, x, y), id(sheet, x + 1, y), id(sheet, x + 1, y + 1), id(sheet, x, y + 1)})
          m.face_indices.push_back(i);
        m.face_offsets.push_back(static_cast<int>(m.face_indices.size()));
      }
  const int lower_edge = id(0, 10, h - 1), upper_edge = id(1, 10, 0);
  RowMatrixXd values(2, 3);
  values << 0, -2, 0, 0, 3, 0;
  const RowMatrixXd f = biharmonic_interpolate(m, m.vertex_count(), {lower_edge, upper_edge}, values);
  EXPECT_NEAR(f(lower_edge, 1), -2.0, 1e-3);
  EXPECT_NEAR(f(upper_edge, 1), 3.0, 1e-3);
  EXPECT_LT(f(id(0, 11, h - 1), 1), -1.5);  // the neighbour on its own sheet follows
  EXPECT_GT(f(id(1, 11, 0), 1), 2.5);
  const RowMatrixXd faded = biharmonic_interpolate(m, m.vertex_count(), {lower_edge, upper_edge}, values, 3.0);
  EXPECT_NEAR(faded(upper_edge, 1), 3.0, 1e-2);
  EXPECT_LT(std::abs(faded(id(1, 10, h - 1), 1)), 0.05);  // ten edges away
  EXPECT_GT(std::abs(f(id(1, 10, h - 1), 1)), 1.0);      // without decay it does not fade
  EXPECT_THROW(biharmonic_interpolate(m, m.vertex_count(), {m.vertex_count()}, values.topRows(1)), Error);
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

namespace {

const Eigen::Vector3d kRadii(1.15, 0.85, 1.0);  // rigid motions of the start shape show on its surface

// The ellipsoid (cm) the next tests deform, in a rings x segments topology.
Mesh ellipsoid(int rings, int segments) {
  Mesh m = sphere(rings, segments, kRadii);
  m.vertices *= 11.f;
  return m;
}

// face_landmarks() moved onto the ellipsoid's surface, so that they move with it.
Landmarks landmarks_on_ellipsoid() {
  Landmarks lm = face_landmarks();
  for (Eigen::Index k = 0; k < lm.points.rows(); ++k)
    lm.points.row(k) /= (lm.points.row(k).array() / (11.0 * kRadii.transpose().cast<float>().array())).matrix().norm();
  return lm;
}

// A bump on the ellipsoid's front, as a displacement of point p.
Eigen::Vector3d front_bump(const Eigen::Vector3d& p) {
  return p.normalized() * 0.8 * std::exp(-(p - Eigen::Vector3d(0, 0, 11)).squaredNorm() / 30.0);
}

}  // namespace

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

// The landmark frame, similarities and the thin-plate spline.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hyojo/error.hpp"
#include "hyojo/scan/transform.hpp"

#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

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

TEST(Similarity, SmallAngleStepTurnsAboutTheCentre) {
  const Eigen::Vector3d centre(1, 2, 3), w(0.01, -0.02, 0.03), t(0.5, 0, -0.25);
  const Similarity step = small_angle_step(w, t, centre);
  EXPECT_LT((step.R - Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()).norm(), 1e-15);
  EXPECT_LT((step.apply(centre) - (centre + t)).norm(), 1e-14);  // the centre only translates
  EXPECT_EQ(step.s, 1.0);
  const Similarity none = small_angle_step(Eigen::Vector3d::Zero(), t, centre);
  EXPECT_TRUE(none.R.isIdentity());
  EXPECT_LT((none.t - t).norm(), 1e-15);
}

// The work frame (scan's landmark frame in centimetres) and the landmark pairs placed in it.
#include <gtest/gtest.h>

#include "hyojo/error.hpp"
#include "hyojo/scan/frame.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

TEST(WorkFrame, PutsBothFacesInTheScansFrameInCentimetres) {
  const Landmarks tlm = face_landmarks();  // cm
  Landmarks slm = face_landmarks();
  const Eigen::Matrix3d R = rotation(0.2, -0.4, 0.1);
  for (int i = 0; i < slm.size(); ++i)  // the scan: turned, moved and in millimetres
    slm.points.row(i) = (10.0 * (R * tlm.points.row(i).transpose().cast<double>()) + Eigen::Vector3d(5, -3, 40))
                            .transpose()
                            .cast<float>();
  slm.units = "mm";
  const WorkFrame f = work_frame(tlm, slm, "", "", 0.0);
  EXPECT_EQ(f.template_units, "cm");
  EXPECT_EQ(f.scan_units, "mm");
  EXPECT_DOUBLE_EQ(f.work_per_normalized, 0.1);            // scan millimetres -> work centimetres
  EXPECT_DOUBLE_EQ(f.template_to_normalized.s, 10.0);      // template cm -> scan mm
  for (int i = 0; i < tlm.size(); ++i) {
    const Eigen::Vector3d t = f.template_to_work.apply(tlm.points.row(i).transpose().cast<double>());
    const Eigen::Vector3d s = f.scan_to_work.apply(slm.points.row(i).transpose().cast<double>());
    EXPECT_LT((t - s).norm(), 1e-4) << tlm.names[i];  // the same face lands on itself
  }
  EXPECT_LT(f.template_to_work.apply(tlm.point("glabella", "")).norm(), 1e-9);
  EXPECT_EQ(work_frame(tlm, slm, "mm", "mm", 0.0).template_to_normalized.s, 1.0);  // given units win
}

TEST(WorkFrame, PairsSharedLandmarksWithTheirNearestVertex) {
  const Landmarks tlm = face_landmarks();
  Landmarks slm = face_landmarks();
  slm.names[slm.find("lm08")] = "chin";  // not in the template
  const WorkFrame f = work_frame(tlm, slm, "", "", 0.0);
  RowMatrixXd vertices(3, 3);
  vertices << 0, 0, 0, 0, 0.5, 2, 50, 50, 50;
  const LandmarkPairs p = pair_landmarks(tlm, slm, f, vertices, {"lm30"});
  EXPECT_EQ(p.size(), tlm.size() - 2);  // lm08 unshared, lm30 ignored
  for (int k = 0; k < p.size(); ++k) {
    EXPECT_LT((p.on_template.row(k) - p.on_scan.row(k)).norm(), 1e-5);
    Eigen::Index best = 0;
    (vertices.rowwise() - p.on_template.row(k)).rowwise().squaredNorm().minCoeff(&best);
    EXPECT_EQ(p.vertex[k], best);
  }
  try {
    pair_landmarks(tlm, slm, f, vertices, {"lm30", "lm48", "lm54", "subnasale"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("need 4"), std::string::npos) << e.what();
  }
}

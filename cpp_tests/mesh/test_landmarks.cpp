// Landmark files: JSON, MeshLab .pp and CSV readers, and what they say when a file is bad.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hyojo/error.hpp"
#include "hyojo/mesh/landmarks.hpp"

#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::test_data;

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

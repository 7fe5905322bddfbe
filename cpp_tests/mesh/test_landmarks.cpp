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

namespace {

std::string landmark_error(const std::string& name, const std::string& text) {
  try {
    read_landmarks(write_temp(name, text));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Landmarks, DeeplyNestedJsonIsAnErrorNotAStackOverflow) {
  const std::string deep = "{\"extra\": " + std::string(100000, '[') + std::string(100000, ']') +
                           ", \"points\": {\"pupil_right\": [-3, 0, 0], \"pupil_left\": [3, 0, 0]}}";
  EXPECT_NE(landmark_error("lm_deep.json", deep).find("nested deeper"), std::string::npos);
}

TEST(Landmarks, AKeyTwiceIsAnError) {
  const std::string twice = "{\"points\": {\"pupil_right\": [-3, 0, 0]}, \"points\": {\"pupil_left\": [3, 0, 0]}}";
  EXPECT_NE(landmark_error("lm_twice.json", twice).find("\"points\" appears twice"), std::string::npos)
      << landmark_error("lm_twice.json", twice);
  const std::string units = "{\"units\": \"cm\", \"units\": \"mm\", \"points\": {\"a\": [0, 0, 0]}}";
  EXPECT_NE(landmark_error("lm_units.json", units).find("\"units\" appears twice"), std::string::npos);
}

TEST(Landmarks, CutUnicodeEscapeIsAnError) {
  EXPECT_NE(landmark_error("lm_escape.json", "{\"points\": {\"a\\u12").find("escape"), std::string::npos);
}

TEST(Landmarks, LongPpAttributeReadsWithoutRecursion) {
  // A 30 KB attribute value, then a real point list: read in linear time.
  const std::string pp = "<PickedPoints><point name=\"pupil_right\" comment=\"" + std::string(30000, 'x') +
                         "\" x=\"-3\" y=\"0\" z=\"0\"/><point name=\"pupil_left\" x=\"3\" y=\"0\" z=\"0\"/>"
                         "</PickedPoints>";
  const Landmarks lm = read_landmarks(write_temp("lm_long.pp", pp));
  EXPECT_EQ(lm.size(), 2);
  EXPECT_EQ(lm.units, "cm");
  const std::string unclosed = "<PickedPoints><point name=\"a\" x=\"1\" y=\"2\" z=\"3\"";
  EXPECT_NE(landmark_error("lm_unclosed.pp", unclosed).find("not closed"), std::string::npos);
  EXPECT_NE(landmark_error("lm_pointer.pp", "<pointer x=\"1\" y=\"1\" z=\"1\"/>").find("no <point>"), std::string::npos);
}

TEST(Landmarks, DeclaredUnitsMustFitThePupilDistance) {
  // Declared mm, written in cm: every distance would be reported ten times too small.
  const std::string cm_as_mm = "{\"units\": \"mm\", \"points\": {\"pupil_right\": [-3.1, 0, 0], \"pupil_left\": [3.1, 0, 0]}}";
  const std::string message = landmark_error("lm_cm_as_mm.json", cm_as_mm);
  EXPECT_NE(message.find("declares units 'mm'"), std::string::npos) << message;
  EXPECT_NE(message.find("which is cm"), std::string::npos) << message;
  const std::string mm_as_cm = "pupil_right,-31,0,0\npupil_left,31,0,0\n";
  EXPECT_EQ(landmark_error("lm_mm_detected.csv", mm_as_cm), "");  // undeclared: detected as mm
}

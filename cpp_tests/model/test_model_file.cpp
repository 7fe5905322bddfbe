// The .hyojo file: round trip, and damaged, truncated or future files rejected.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "hyojo/error.hpp"
#include "hyojo/model/model_file.hpp"
#include "synthetic_faces.hpp"
#include "test_files.hpp"

using namespace hyojo;
using hyojo::test::read_all;

namespace {

std::string temp_path(const std::string& name) { return std::string(HYOJO_TEST_TMPDIR) + "/" + name; }

std::string error_of(const std::string& bytes) {
  try {
    load_model_bytes(bytes, "test.hyojo");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ModelFile, RoundTripKeepsEverything) {
  const Model& m = test_data::shared_model();
  const std::string path = temp_path("roundtrip.hyojo");
  save_model(path, m);
  const Model back = load_model(path);
  EXPECT_EQ(back.vertex_count, m.vertex_count);
  EXPECT_EQ(back.expressions, m.expressions);
  EXPECT_EQ(back.subjects, m.subjects);
  EXPECT_EQ(back.method, m.method);
  for (const auto& e : m.expressions) {
    EXPECT_EQ((back.target_displacement(e, 1.3) - m.target_displacement(e, 1.3)).cwiseAbs().maxCoeff(), 0.f) << e;
    EXPECT_EQ((back.classify(m.target_displacement(e, 1.0)) - m.classify(m.target_displacement(e, 1.0))).norm(), 0.0);
  }
  std::remove(path.c_str());
}

TEST(ModelFile, RejectsDamagedTruncatedAndFutureFiles) {
  const std::string path = temp_path("damaged.hyojo");
  save_model(path, test_data::shared_model());
  const std::string good = read_all(path);
  std::remove(path.c_str());
  ASSERT_EQ(error_of(good), "");

  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  EXPECT_NE(error_of(flipped).find("checksum"), std::string::npos) << error_of(flipped);

  EXPECT_NE(error_of(good.substr(0, good.size() - 100)).find("truncated"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, 12)).find("truncated"), std::string::npos);

  std::string future = good;
  future[8] = 99;  // format version field
  EXPECT_NE(error_of(future).find("newer"), std::string::npos) << error_of(future);

  EXPECT_NE(error_of("# just some text file\n").find("not a Hyojo model"), std::string::npos);
  EXPECT_THROW(load_model(temp_path("does-not-exist.hyojo")), Error);
}


// Point clouds in: XYZ text (colours 0-255 or 0-1), PLY without faces, and the checks a cloud
// passes before registration, each error naming the file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "hyojo/error.hpp"
#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/point_cloud_io.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;

namespace {

std::string temp_path(const std::string& name) { return std::string(HYOJO_TEST_TMPDIR) + "/" + name; }

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The error read_mesh gives for `path` (empty when it reads).
std::string read_error(const std::string& path) {
  try {
    read_mesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string check_error(const Mesh& cloud) {
  try {
    check_point_cloud(cloud, "cloud.xyz");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PointCloudIo, ReadsXyzWithAndWithoutColours) {
  const Mesh bytes = read_mesh(write_text("bytes.xyz", "# scanner export\n1 2 3 255 0 51\n\n4 5 6 0 255 0\n"));
  ASSERT_EQ(bytes.vertex_count(), 2);
  EXPECT_EQ(bytes.face_count(), 0);
  EXPECT_EQ(bytes.vertices(1, 2), 6.f);
  ASSERT_EQ(bytes.colors.rows(), 2);
  EXPECT_NEAR(bytes.colors(0, 0), 1.f, 1e-6f);
  EXPECT_NEAR(bytes.colors(0, 2), 0.2f, 1e-6f);
  const Mesh unit = read_mesh(write_text("unit.XYZ", "1 2 3 0.5 0.25 1\r\n4 5 6 0 1 0\r\n"));
  EXPECT_NEAR(unit.colors(0, 1), 0.25f, 1e-6f);  // nothing above 1: the file is in 0-1
  const Mesh plain = read_mesh(write_text("plain.xyz", "1,2,3\n4,5,6"));
  EXPECT_EQ(plain.vertex_count(), 2);
  EXPECT_EQ(plain.colors.rows(), 0);
}

TEST(PointCloudIo, BadXyzRowsNameTheFileAndLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"1 2 3\nnan 0 0\n", "line 2: a coordinate is NaN or infinite"},
      {"1 2 3 10 20 30\n1 2 3 300 0 0\n", "line 2: colour 300 is out of range (use 0-255 or 0-1)"},
      {"1 2 3 -1 0 0\n", "line 1: colour -1 is out of range"},
      {"1 2 3\n1 2 3 4 5 6\n", "line 2: 6 numbers but the rows before have 3"},
      {"1 2\n", "line 1: 2 numbers; a point is x y z or x y z r g b"},
      {"x y z\n", "line 1: not a row of numbers"},
      {"# only a comment\n", "holds no points"},
  };
  int k = 0;
  for (const auto& [text, message] : cases) {
    const std::string path = write_text("bad" + std::to_string(k++) + ".xyz", text);
    const std::string error = read_error(path);
    EXPECT_EQ(error.rfind(path, 0), 0u) << error;
    EXPECT_NE(error.find(message), std::string::npos) << error;
  }
}

TEST(PointCloudIo, ReadsPlyWithoutFacesBinaryAndAscii) {
  Mesh cloud = test_data::sphere_cap_cloud(1500, 10.0);
  cloud.colors = RowMatrixX3f::Constant(1500, 3, 0.4f);
  for (const bool binary : {true, false}) {
    write_mesh(temp_path("cloud.ply"), cloud, binary);  // "element face 0"
    const Mesh back = read_mesh(temp_path("cloud.ply"));
    EXPECT_EQ(back.face_count(), 0);
    EXPECT_TRUE(back.vertices.isApprox(cloud.vertices, 1e-5f));
    ASSERT_EQ(back.colors.rows(), 1500);
    EXPECT_NEAR(back.colors(7, 1), 0.4f, 1e-2f);
    EXPECT_EQ(check_error(back), "");
  }
  // No face element at all, as scanners write them; the header is checked first as for meshes.
  std::ostringstream ascii;
  ascii << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
        << "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(read_mesh(write_text("vertices.ply", ascii.str())).vertex_count(), 3);
  const std::string cut = write_text("cut.ply", ascii.str().substr(0, ascii.str().size() - 6));
  EXPECT_NE(read_error(cut).find("truncated PLY file"), std::string::npos) << read_error(cut);
}

TEST(PointCloudIo, CloudsUnfitToRegisterAreRefused) {
  const Mesh good = test_data::sphere_cap_cloud(2000, 10.0);
  EXPECT_EQ(check_error(good), "");
  EXPECT_EQ(check_error(test_data::sphere_cap_cloud(999, 10.0)),
            "cloud.xyz is a point cloud of 999 points; registration needs at least 1000 (a whole face scan)");
  Mesh flat = good;
  flat.vertices.col(2).setConstant(3.f);
  flat.vertices.col(2) += 1e-4f * good.vertices.col(0);  // a tilted board is a plane too
  EXPECT_NE(check_error(flat).find("cloud.xyz: all points lie on a plane"), std::string::npos) << check_error(flat);
  Mesh nan = good;
  nan.vertices(10, 1) = std::nanf("");
  EXPECT_NE(check_error(nan).find("cloud.xyz: vertex 10 has a NaN"), std::string::npos) << check_error(nan);
  Mesh bright = good;
  bright.colors = RowMatrixX3f::Constant(2000, 3, 0.5f);
  bright.colors(4, 2) = 1.5f;  // a float-colour PLY in 0-255 would be read as this
  EXPECT_NE(check_error(bright).find("cloud.xyz: point 4 has a colour out of range"), std::string::npos);
}

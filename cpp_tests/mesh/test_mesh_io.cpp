// Mesh IO: OBJ and PLY round trips with colours, file order kept, bad files named in errors.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <future>

#include "hyojo/error.hpp"
#include "hyojo/mesh/mesh.hpp"

using namespace hyojo;

namespace {

std::string temp_path(const std::string& name) { return std::string(HYOJO_TEST_TMPDIR) + "/" + name; }

Mesh quad_strip() {
  Mesh m;
  m.vertices.resize(6, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0.5f, 2, 1, 0;
  m.colors = RowMatrixX3f::Constant(6, 3, 0.2f);
  m.colors(4, 0) = 1.f;
  m.face_offsets = {0, 4, 8};
  m.face_indices = {0, 1, 4, 3, 1, 2, 5, 4};
  return m;
}

}  // namespace

TEST(MeshIo, RoundTripsObjAndPly) {
  for (const char* name : {"strip.obj", "strip.ply"}) {
    for (bool binary : {true, false}) {
      const Mesh m = quad_strip();
      write_mesh(temp_path(name), m, binary);
      const Mesh back = read_mesh(temp_path(name));
      ASSERT_EQ(back.vertex_count(), 6) << name;
      EXPECT_TRUE(back.vertices.isApprox(m.vertices, 1e-5f)) << name;
      ASSERT_EQ(back.colors.rows(), 6) << name;
      EXPECT_NEAR(back.colors(4, 0), 1.f, 1e-2f) << name;
      EXPECT_NEAR(back.colors(0, 1), 0.2f, 1e-2f) << name;
      EXPECT_EQ(back.face_indices, m.face_indices) << name;
      EXPECT_EQ(back.face_offsets, m.face_offsets) << name;
    }
  }
}

TEST(MeshIo, KeepsVertexOrderOfNonManifoldFilesAndPointClouds) {
  const std::string path = temp_path("nonmanifold.obj");
  {
    std::ofstream f(path);
    f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nv 5 5 5\nf 1 2 3\nf 2 3 4\nf 1 2 4\n";
  }
  const Mesh m = read_mesh(path);
  EXPECT_EQ(m.vertex_count(), 5);  // OpenMesh's kernel would duplicate vertices here
  EXPECT_EQ(m.face_count(), 3);
  EXPECT_EQ(m.vertices(4, 0), 5.f);

  const std::string cloud = temp_path("cloud.obj");
  {
    std::ofstream f(cloud);
    f << "v 0 0 0 0.1 0.2 0.3\nv 1 0 0 0.4 0.5 0.6\n";
  }
  const Mesh c = read_mesh(cloud);
  EXPECT_EQ(c.vertex_count(), 2);
  EXPECT_EQ(c.face_count(), 0);
  ASSERT_EQ(c.colors.rows(), 2);
  EXPECT_NEAR(c.colors(1, 2), 0.6f, 1e-6f);
}

TEST(MeshIo, BadFilesNameThemselves) {
  const std::string empty = temp_path("empty.obj");
  { std::ofstream f(empty); }
  const std::string nan = temp_path("nan.obj");
  { std::ofstream f(nan); f << "v 0 0 0\nv nan 1 0\nv 0 1 0\nf 1 2 3\n"; }
  for (const std::string& path : {empty, nan, temp_path("missing.ply"), temp_path("mesh.stl")}) {
    try {
      read_mesh(path);
      FAIL() << path << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

namespace {

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The message read_mesh gives for `bytes` written to `name`, or "" when the file was accepted.
std::string mesh_error(const std::string& name, const std::string& bytes) {
  const std::string path = write_file(name, bytes);
  try {
    read_mesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const std::string kPlyHead = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kPlyBody = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

}  // namespace

TEST(MeshIo, DamagedPlyHeadersAreRefusedBeforeOpenMeshSeesThem) {
  ASSERT_EQ(mesh_error("good.ply", kPlyHead + kPlyBody), "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"ply\nformat ascii 1.0\nproperty float x\nelement vertex 3\nend_header\n0 0 0\n", "'property' before any"},
      {"ply\nformat ascii 1.0\nelement vertex 3x\nproperty float x\nend_header\n", "needs a name and a count"},
      {"ply\nformat ascii 1.0\nelement vertex\nproperty float x\nend_header\n", "needs a name and a count"},
      {"ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n", "needs a name and a count"},
      {"ply\nformat ascii 2.0\nelement vertex 3\nend_header\n", "unknown format"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n", "lacks property 'z'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "known type"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n", "no end_header"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1000000\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n\x01\x02",
       "truncated PLY file"},
      {"plyx\nformat ascii 1.0\n", "must start with the line 'ply'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n", "appears twice"},
      {"ply\nformat ascii 1.0\nbogus line\nend_header\n", "unknown keyword"},
  };
  for (const auto& [bytes, expected] : cases) {
    const std::string message = mesh_error("bad.ply", bytes);
    EXPECT_NE(message.find(expected), std::string::npos) << bytes << "\n-> " << message;
    EXPECT_NE(message.find("bad.ply"), std::string::npos) << message;
  }
}

TEST(MeshIo, ElementLinesThatHangOpenMeshAreRefusedWithinADeadline) {
  // Each of these element lines, given to OpenMesh 9.0's PLY reader directly, never returns
  // (its header loop reads words until end_header from a stream whose count read failed; "-1"
  // throws bad_alloc instead). The header check refuses them before OpenMesh runs; the deadline
  // makes a regression fail here instead of hanging the suite.
  const std::string rest = "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n" + kPlyBody;
  for (const std::string line : {"element vertex abc", "element vertex", "element", "element 3",
                                 "element vertex 99999999999", "element vertex 4294967296", "element vertex -1"}) {
    const std::string bytes = "ply\nformat ascii 1.0\n" + line + "\n" + rest;
    auto reading = std::async(std::launch::async, [bytes] { return mesh_error("hang.ply", bytes); });
    if (reading.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
      ADD_FAILURE() << "'" << line << "' still reading after 20 s";
      std::_Exit(1);  // the reader thread cannot be stopped; waiting for it would hang ctest
    }
    const std::string message = reading.get();
    EXPECT_NE(message.find("hang.ply: damaged PLY header (line 3: '" + line), std::string::npos)
        << line << " -> " << message;
  }
}

TEST(MeshIo, FaceListsShorterThanDeclaredAreRefused) {
  // A binary face list whose count byte claims 200 corners: the body is long enough for the
  // header's least size, but the reader runs off the end; either OpenMesh says so or fewer faces
  // than declared come back, and both must be an error naming the file.
  std::string body;
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  body.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const int corners[3] = {0, 1, 2};
  for (unsigned char count : {3, 200, 3}) {
    body.push_back(static_cast<char>(count));
    body.append(reinterpret_cast<const char*>(corners), sizeof corners);
  }
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 3\n"
                           "property list uchar int vertex_indices\nend_header\n";
  const std::string message = mesh_error("short_faces.ply", head + body);
  EXPECT_NE(message.find("short_faces.ply: damaged PLY body (element 'face' row 2: list 'vertex_indices' claims "
                         "200 values, more than the rest of the file holds)"),
            std::string::npos)
      << message;
}

TEST(MeshIo, BinaryListCountsAreCheckedAgainstTheFile) {
  // An int count of 2^31 - 1 would have OpenMesh resize a vector to 8 GiB; a negative one wraps.
  std::string body;
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  body.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list int int vertex_indices\nend_header\n";
  for (const int count : {2147483647, -3}) {
    std::string face(reinterpret_cast<const char*>(&count), sizeof count);
    const int corners[3] = {0, 1, 2};
    face.append(reinterpret_cast<const char*>(corners), sizeof corners);
    const std::string message = mesh_error("huge_list.ply", head + body + face);
    const std::string expected = count < 0 ? "list 'vertex_indices' has a negative count, -3"
                                           : "claims 2147483647 values, more than the rest of the file holds";
    EXPECT_NE(message.find("huge_list.ply: damaged PLY body (element 'face' row 1: "), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  // Big-endian counts are read as such: 3 written big-endian is fine, read little-endian it is 50331648.
  std::string big = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
  big.append(36, '\0');
  big += std::string("\0\0\0\x03", 4);
  for (int corner : {0, 1, 2}) big += std::string("\0\0\0", 3) + static_cast<char>(corner);
  EXPECT_EQ(mesh_error("big_endian.ply", big), "");
}

TEST(MeshIo, AsciiPlyRowsAreCheckedLineByLineBeforeOpenMeshSeesThem) {
  // Found by `make fuzz` (fuzz/seeds/mesh_reader/regression_ply_vertex_row_split_over_two_lines):
  // a vertex row split over two lines shifted every later value, a coordinate became a face's list
  // count, and OpenMesh allocated for 20 s up to 2 GiB, then threw bad_alloc without the file name.
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nproperty uchar red\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(mesh_error("rows.ply", head + "0 0 0 255\n1 0 0 0\n0 1 0 9\n3 0 1 2\n"), "");
  // Blank lines, a '+' sign and CRLF line ends are read as OpenMesh reads them.
  ASSERT_EQ(mesh_error("rows.ply", head + "0 0 0 255\r\n\n1 0 +0 0\r\n0 1 0 9\n\n3 0 1 2"), "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0 0 0 255\n1 0\n0 0\n0 1 0 9\n3 0 1 2\n", "(line 12, element 'vertex' row 2: the line ends before property 'z')"},
      {"0 0 0 255 7\n1 0 0 0\n0 1 0 9\n3 0 1 2\n", "(line 11, element 'vertex' row 1: 5 values where the header declares 4"},
      {"0 0 0 255\n1 0 0 0\n0 1 0 9\n-22.0 0 1 2\n", "list 'vertex_indices' has count '-22.0', not a whole number from 0 up"},
      {"0 0 0 255\n1 0 0 0\n0 1 0 9\n-3 0 1 2\n", "has count '-3', not a whole number from 0 up"},
      {"0 0 0 255\n1 0 0 0\n0 1 0 9\n200 0 1 2\n", "(line 14, element 'face' row 1: list 'vertex_indices' claims 200 values but the line holds 3)"},
      {"0 0 0 255\n1 0 0 0\n0 1 0 9\n3 0 1.5 2\n", "'1.5' is not an integer (property 'vertex_indices')"},
      {"0 0 0 255\n1 x 0 0\n0 1 0 9\n3 0 1 2\n", "'x' is not a number (property 'y')"},
      {"0 0 0 255\n1 0 0 0\n0 1 0 9\n", "truncated PLY file (the header declares 3 vertices and 1 faces, 4 lines, but 3 follow it)"},
  };
  for (const auto& [rows, expected] : cases) {
    const std::string message = mesh_error("rows.ply", head + rows);
    EXPECT_NE(message.find("rows.ply: "), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << rows << "\n-> " << message;
  }
}

TEST(MeshIo, FilesCutShortAreRefusedByTheirCounts) {
  // An ASCII PLY cut inside its face list: OpenMesh alone would read 2 faces, the second made up.
  const std::string two_faces = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                                "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n";
  EXPECT_NE(mesh_error("cut_faces.ply", two_faces).find("6 lines, but 5 follow it"), std::string::npos)
      << mesh_error("cut_faces.ply", two_faces);
  // An OBJ whose face line cannot be read (an index that is not a number).
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 x\n";
  const std::string message = mesh_error("bad_face.obj", obj);
  EXPECT_NE(message.find("bad_face.obj"), std::string::npos) << message;
}

TEST(MeshIo, ObjFaceCornersAreCheckedBeforeOpenMeshSeesThem) {
  // Found by `make fuzz`: a face line with no readable corner fails an assertion inside OpenMesh's
  // OBJ reader, which aborts the whole process.
  const std::string no_corner = "v 0 0 0\nv 1 0 0\nv 1 1 0.5\nvt 0 0\nf /31i a2n 1 0 0\n";
  std::string message = mesh_error("no_corner.obj", no_corner);
  EXPECT_NE(message.find("no_corner.obj: line 5: face corner '/31i' is not a vertex number"), std::string::npos)
      << message;
  message = mesh_error("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_NE(message.find("face corner '0' is not a vertex number"), std::string::npos) << message;
  message = mesh_error("past_end.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_NE(message.find("a face uses vertex 9 but the file has 3 vertices"), std::string::npos) << message;
  message = mesh_error("two_corners.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");
  EXPECT_NE(message.find("a face needs at least 3 corners, this has 2"), std::string::npos) << message;
  // Relative and slash forms still read.
  const std::string path = temp_path("forms.obj");
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf -3//1 -2 -1\n";
  const Mesh mesh = read_mesh(path);
  EXPECT_EQ(mesh.face_offsets.size(), 3u);
}

// The OBJ reader: the same mesh as OpenMesh's PLY path gives, the forms OBJ writers use, colours
// only when every vertex has one, and files read on several threads at once.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "hyojo/error.hpp"
#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/obj_reader.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;

namespace {

std::string temp_path(const std::string& name) { return std::string(HYOJO_TEST_TMPDIR) + "/" + name; }

}  // namespace

TEST(ObjReader, ReadsWhatThePlyPathReads) {
  Mesh m = test_data::sphere(24, 32);
  m.colors = RowMatrixX3f::Constant(m.vertex_count(), 3, 0.25f);
  write_mesh(temp_path("sphere.obj"), m);
  write_mesh(temp_path("sphere.ply"), m, false);
  const Mesh obj = read_obj(temp_path("sphere.obj")), ply = read_mesh(temp_path("sphere.ply"));
  ASSERT_EQ(obj.vertex_count(), ply.vertex_count());
  EXPECT_TRUE(obj.vertices.isApprox(ply.vertices, 1e-6f));
  EXPECT_EQ(obj.face_offsets, ply.face_offsets);
  EXPECT_EQ(obj.face_indices, ply.face_indices);
  ASSERT_EQ(obj.colors.rows(), obj.vertex_count());
  EXPECT_NEAR(obj.colors(5, 1), 0.25f, 1e-6f);
}

TEST(ObjReader, ReadsTheFormsWritersUse) {
  const std::string path = temp_path("forms_crlf.obj");
  std::ofstream(path, std::ios::binary) << "# exported\r\nmtllib a.mtl\r\no face\r\nv 0 0 0 1 0 0\r\n"
                                           "v +1.5 0 0 0 1 0\r\nv 0 1e0 0\r\n\tv -1 -1 .5\r\nvn 0 0 1\r\n"
                                           "vt 0.5 0.5\r\ns off\r\nusemtl skin\r\nf 1/1/1 2/1/1 3/1/1 4/1/1\r\n"
                                           "f -4 -3 -1";
  const Mesh m = read_obj(path);
  ASSERT_EQ(m.vertex_count(), 4);
  EXPECT_EQ(m.vertices(1, 0), 1.5f);
  EXPECT_EQ(m.vertices(3, 2), 0.5f);
  EXPECT_EQ(m.colors.rows(), 0);  // two of the four vertices have no colour: none are kept
  EXPECT_EQ(m.face_offsets, (std::vector<int>{0, 4, 7}));
  EXPECT_EQ(m.face_indices, (std::vector<int>{0, 1, 2, 3, 0, 1, 3}));
  EXPECT_THROW(read_obj(temp_path("none.obj")), Error);
}

TEST(ObjReader, ReadsOnSeveralThreadsAtOnce) {
  const Mesh m = test_data::sphere(40, 60);
  write_mesh(temp_path("a.obj"), m);
  Mesh first, second;
  std::thread other([&] { second = read_obj(temp_path("a.obj")); });
  first = read_obj(temp_path("a.obj"));
  other.join();
  EXPECT_EQ(first.vertices, second.vertices);
  EXPECT_EQ(first.face_indices, second.face_indices);
}

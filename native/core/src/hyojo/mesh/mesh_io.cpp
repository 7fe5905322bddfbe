// Mesh and point-cloud IO. PLY goes through OpenMesh's parser into flat arrays, OBJ through
// obj_reader, XYZ through point_cloud_io; writing is a plain serializer, since OpenMesh's OBJ
// writer drops vertex colours.
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <vector>

#include "hyojo/atomic_file.hpp"
#include "hyojo/error.hpp"
#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/obj_reader.hpp"
#include "hyojo/mesh/ply_body.hpp"
#include "hyojo/mesh/ply_header.hpp"
#include "hyojo/mesh/point_cloud_io.hpp"

namespace hyojo {
namespace {

namespace OM = OpenMesh;

// Records what the parser reads, in file order. OpenMesh's own mesh kernel would
// duplicate vertices of non-manifold faces, which breaks vertex correspondence.
class FlatImporter final : public OM::IO::BaseImporter {
 public:
  std::vector<float> points, colors;
  std::vector<char> has_color;
  std::vector<int> offsets{0}, indices;

  OM::VertexHandle add_vertex(const OM::Vec3f& p) override {
    points.insert(points.end(), {p[0], p[1], p[2]});
    colors.insert(colors.end(), {0.f, 0.f, 0.f});
    has_color.push_back(0);
    return OM::VertexHandle(static_cast<int>(has_color.size()) - 1);
  }
  OM::VertexHandle add_vertex() override { return add_vertex(OM::Vec3f(0, 0, 0)); }
  OM::HalfedgeHandle add_edge(OM::VertexHandle, OM::VertexHandle) override { return OM::HalfedgeHandle(); }
  OM::FaceHandle add_face(const VHandles& vh) override {
    for (const auto& v : vh) indices.push_back(v.idx());
    offsets.push_back(static_cast<int>(indices.size()));
    return OM::FaceHandle(static_cast<int>(offsets.size()) - 2);
  }
  OM::FaceHandle add_face(OM::HalfedgeHandle) override { return OM::FaceHandle(); }
  void add_face_texcoords(OM::FaceHandle, OM::VertexHandle, const std::vector<OM::Vec2f>&) override {}
  void add_face_texcoords(OM::FaceHandle, OM::VertexHandle, const std::vector<OM::Vec3f>&) override {}
  void set_face_texindex(OM::FaceHandle, int) override {}
  void set_point(OM::VertexHandle v, const OM::Vec3f& p) override {
    if (valid(v)) for (int k = 0; k < 3; ++k) points[3 * v.idx() + k] = p[k];
  }
  void set_halfedge(OM::VertexHandle, OM::HalfedgeHandle) override {}
  void set_normal(OM::VertexHandle, const OM::Vec3f&) override {}
  void set_normal(OM::VertexHandle, const OM::Vec3d&) override {}
  void set_color(OM::VertexHandle v, const OM::Vec3uc& c) override {
    set_rgb(v, c[0] / 255.f, c[1] / 255.f, c[2] / 255.f);
  }
  void set_color(OM::VertexHandle v, const OM::Vec4uc& c) override {
    set_rgb(v, c[0] / 255.f, c[1] / 255.f, c[2] / 255.f);
  }
  void set_color(OM::VertexHandle v, const OM::Vec3f& c) override { set_rgb(v, c[0], c[1], c[2]); }
  void set_color(OM::VertexHandle v, const OM::Vec4f& c) override { set_rgb(v, c[0], c[1], c[2]); }
  void set_texcoord(OM::VertexHandle, const OM::Vec2f&) override {}
  void set_status(OM::VertexHandle, const OM::Attributes::StatusInfo&) override {}
  void set_next(OM::HalfedgeHandle, OM::HalfedgeHandle) override {}
  void set_face(OM::HalfedgeHandle, OM::FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(OM::HalfedgeHandle, const OM::Vec2f&) override {}
  void set_texcoord(OM::VertexHandle, const OM::Vec3f&) override {}
  void set_texcoord(OM::HalfedgeHandle, const OM::Vec3f&) override {}
  void set_status(OM::HalfedgeHandle, const OM::Attributes::StatusInfo&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec3uc&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec4uc&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec3f&) override {}
  void set_color(OM::EdgeHandle, const OM::Vec4f&) override {}
  void set_status(OM::EdgeHandle, const OM::Attributes::StatusInfo&) override {}
  void set_normal(OM::FaceHandle, const OM::Vec3f&) override {}
  void set_normal(OM::FaceHandle, const OM::Vec3d&) override {}
  void set_color(OM::FaceHandle, const OM::Vec3uc&) override {}
  void set_color(OM::FaceHandle, const OM::Vec4uc&) override {}
  void set_color(OM::FaceHandle, const OM::Vec3f&) override {}
  void set_color(OM::FaceHandle, const OM::Vec4f&) override {}
  void set_status(OM::FaceHandle, const OM::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
  size_t n_vertices() const override { return has_color.size(); }
  size_t n_faces() const override { return offsets.size() - 1; }
  size_t n_edges() const override { return 0; }

 private:
  bool valid(OM::VertexHandle v) const {
    return v.idx() >= 0 && v.idx() < static_cast<int>(has_color.size());
  }
  void set_rgb(OM::VertexHandle v, float r, float g, float b) {
    if (!valid(v)) return;
    colors[3 * v.idx()] = r;
    colors[3 * v.idx() + 1] = g;
    colors[3 * v.idx() + 2] = b;
    has_color[v.idx()] = 1;
  }
};

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void silence_openmesh() {
  static const bool done = [] {
    ::omlog().disable();
    ::omout().disable();
    ::omerr().disable();
    return true;
  }();
  (void)done;
}

// The header and the body checked before OpenMesh parses the file (ply_header.hpp, ply_body.hpp):
// OpenMesh trusts the counts it reads and repeats the last values past the end of a cut file.
PlyHeader check_ply_file(const std::string& path, uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string head(std::min<uint64_t>(size, 1 << 16), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const PlyHeader header = check_ply_header(head, size, path);
  in.clear();
  in.seekg(static_cast<std::streamoff>(header.header_bytes));
  check_ply_body(in, header, path);
  return header;
}

void check_count(long long read, long long declared, const char* what, const std::string& path) {
  if (read != declared)
    throw Error(path + ": " + std::to_string(declared) + " " + what + " in the file but " + std::to_string(read) +
                " could be read: the file is truncated or damaged");
}

}  // namespace

void check_finite(const Eigen::Ref<const RowMatrixX3f>& vertices, const std::string& what) {
  for (Eigen::Index i = 0; i < vertices.rows(); ++i)
    if (!vertices.row(i).allFinite())
      throw Error(what + ": vertex " + std::to_string(i) +
                  " has a NaN or infinite coordinate; fix or remove it");
}

Mesh read_mesh(const std::string& path) {
  silence_openmesh();
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply" && ext != ".xyz")
    throw Error(path + ": unsupported file type '" + ext + "' (use .obj, .ply or .xyz)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": file not found");
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) throw Error(path + ": file is empty");
  if (ext == ".xyz") return read_xyz(path);
  if (ext == ".obj") return read_obj(path);
  const PlyHeader ply = check_ply_file(path, size);

  FlatImporter importer;
  OM::IO::Options options = OM::IO::Options::VertexColor;
  {
    // OpenMesh's readers are singletons that keep the current file's state in members, so two
    // threads (a database registered in parallel) must not parse at once.
    static std::mutex openmesh_readers;
    const std::lock_guard<std::mutex> lock(openmesh_readers);
    bool parsed = false;
    try {
      parsed = OM::IO::IOManager().read(path, importer, options);
    } catch (const std::bad_alloc&) {
      // The body check bounds every count OpenMesh allocates for; this is a last guard.
      throw Error(path + ": too large to read into memory (damaged counts?)");
    }
    if (!parsed) throw Error(path + ": cannot be parsed as " + ext.substr(1) + " (damaged or not a mesh file)");
  }
  const int n = static_cast<int>(importer.n_vertices());
  if (n == 0) throw Error(path + ": holds no vertices");
  check_count(n, ply.vertices, "vertices", path);
  check_count(static_cast<long long>(importer.n_faces()), ply.faces, "faces", path);

  Mesh mesh;
  mesh.vertices = Eigen::Map<const RowMatrixX3f>(importer.points.data(), n, 3);
  check_finite(mesh.vertices, path);
  // Colours are kept only when every vertex has one.
  bool all_colored = options.check(OM::IO::Options::VertexColor);
  for (char c : importer.has_color) all_colored = all_colored && c;
  if (all_colored) mesh.colors = Eigen::Map<const RowMatrixX3f>(importer.colors.data(), n, 3);
  for (int index : importer.indices)
    if (index < 0 || index >= n)
      throw Error(path + ": a face refers to vertex " + std::to_string(index) + " of " +
                  std::to_string(n));
  mesh.face_offsets = std::move(importer.offsets);
  mesh.face_indices = std::move(importer.indices);
  return mesh;
}

namespace {

void write_obj(std::FILE* f, const Mesh& mesh) {
  const bool colored = mesh.colors.rows() == mesh.vertices.rows();
  std::fprintf(f, "# written by Hyojo\n");
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    const auto p = mesh.vertices.row(i);
    if (colored) {
      const auto c = mesh.colors.row(i);
      std::fprintf(f, "v %.6g %.6g %.6g %.4f %.4f %.4f\n", p[0], p[1], p[2], c[0], c[1], c[2]);
    } else {
      std::fprintf(f, "v %.6g %.6g %.6g\n", p[0], p[1], p[2]);
    }
  }
  for (int k = 0; k < mesh.face_count(); ++k) {
    std::fputc('f', f);
    for (int j = mesh.face_offsets[k]; j < mesh.face_offsets[k + 1]; ++j)
      std::fprintf(f, " %d", mesh.face_indices[j] + 1);
    std::fputc('\n', f);
  }
}

void write_ply(std::FILE* f, const Mesh& mesh, bool binary) {
  const bool colored = mesh.colors.rows() == mesh.vertices.rows();
  std::fprintf(f, "ply\nformat %s 1.0\ncomment written by Hyojo\nelement vertex %d\n",
               binary ? "binary_little_endian" : "ascii", mesh.vertex_count());
  std::fprintf(f, "property float x\nproperty float y\nproperty float z\n");
  if (colored) std::fprintf(f, "property uchar red\nproperty uchar green\nproperty uchar blue\n");
  std::fprintf(f, "element face %d\nproperty list uchar int vertex_indices\nend_header\n",
               mesh.face_count());
  auto to_byte = [](float c) {
    return static_cast<unsigned char>(std::lround(std::min(1.f, std::max(0.f, c)) * 255.f));
  };
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) {
    const float p[3] = {mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2)};
    unsigned char c[3] = {0, 0, 0};
    if (colored)
      for (int k = 0; k < 3; ++k) c[k] = to_byte(mesh.colors(i, k));
    if (binary) {
      std::fwrite(p, sizeof(float), 3, f);
      if (colored) std::fwrite(c, 1, 3, f);
    } else {
      std::fprintf(f, "%.6g %.6g %.6g", p[0], p[1], p[2]);
      if (colored) std::fprintf(f, " %d %d %d", c[0], c[1], c[2]);
      std::fputc('\n', f);
    }
  }
  for (int k = 0; k < mesh.face_count(); ++k) {
    const int begin = mesh.face_offsets[k], count = mesh.face_offsets[k + 1] - begin;
    if (binary) {
      const unsigned char n = static_cast<unsigned char>(count);
      std::fwrite(&n, 1, 1, f);
      std::fwrite(mesh.face_indices.data() + begin, sizeof(int), count, f);
    } else {
      std::fprintf(f, "%d", count);
      for (int j = 0; j < count; ++j) std::fprintf(f, " %d", mesh.face_indices[begin + j]);
      std::fputc('\n', f);
    }
  }
}

}  // namespace

void write_mesh(const std::string& path, const Mesh& mesh, bool binary) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply")
    throw Error(path + ": unsupported output type '" + ext + "' (use .obj or .ply)");
  check_finite(mesh.vertices, "mesh for " + path);
  write_file_atomically(path, [&](std::FILE* f) {
    if (ext == ".obj") write_obj(f, mesh);
    else write_ply(f, mesh, binary);
  });
}

}  // namespace hyojo

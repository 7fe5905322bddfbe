// libFuzzer harness: any bytes as an OBJ, PLY or XYZ mesh or point cloud (the first byte picks
// which: bit 1 set is XYZ, else bit 0 set is PLY), read from a file as read_mesh takes a path.
// Refused with hyojo::Error, or read with every face index in range; a read point cloud (no faces)
// then goes through the checks registration makes, which must refuse it or pass it cleanly.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hyojo/error.hpp"
#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/point_cloud_io.hpp"

namespace {

std::string scratch_path(const char* ext) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/hyojo_fuzz_mesh_" + std::to_string(getpid()) + ext;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::string obj = scratch_path(".obj"), ply = scratch_path(".ply"), xyz = scratch_path(".xyz");
  const std::string& path = (data[0] & 2) ? xyz : (data[0] & 1) ? ply : obj;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    const hyojo::Mesh mesh = hyojo::read_mesh(path);
    for (int i : mesh.face_indices)
      if (i < 0 || i >= mesh.vertex_count()) std::abort();  // read_mesh promised every index in range
    if (mesh.face_offsets.back() != static_cast<int>(mesh.face_indices.size())) std::abort();
    if (mesh.colors.rows() != 0 && mesh.colors.rows() != mesh.vertices.rows()) std::abort();
    if (mesh.face_count() == 0) hyojo::check_point_cloud(mesh, path);
  } catch (const hyojo::Error&) {
  }
  return 0;
}

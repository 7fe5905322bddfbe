// libFuzzer harness: any bytes as an OBJ or PLY mesh or point cloud (the first byte picks which),
// read from a file as read_mesh takes a path. Refused with hyojo::Error, or read with every face
// index in range.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hyojo/error.hpp"
#include "hyojo/mesh/mesh.hpp"

namespace {

std::string scratch_path(const char* ext) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/hyojo_fuzz_mesh_" + std::to_string(getpid()) + ext;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::string obj = scratch_path(".obj"), ply = scratch_path(".ply");
  const std::string& path = (data[0] & 1) ? ply : obj;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    const hyojo::Mesh mesh = hyojo::read_mesh(path);
    for (int i : mesh.face_indices)
      if (i < 0 || i >= mesh.vertex_count()) std::abort();  // read_mesh promised every index in range
    if (mesh.face_offsets.back() != static_cast<int>(mesh.face_indices.size())) std::abort();
  } catch (const hyojo::Error&) {
  }
  return 0;
}

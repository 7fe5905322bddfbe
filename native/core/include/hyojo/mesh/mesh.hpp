// A mesh or point cloud as the core sees it, and its file IO (OBJ, PLY through OpenMesh).
#pragma once
#include <string>
#include <vector>

#include "hyojo/types.hpp"

namespace hyojo {

struct Mesh {
  RowMatrixX3f vertices;             // V x 3
  RowMatrixX3f colors;               // V x 3 in 0..1, or 0 rows when the file has none
  std::vector<int> face_offsets{0};  // polygon k is face_indices[face_offsets[k] .. face_offsets[k+1])
  std::vector<int> face_indices;

  int vertex_count() const { return static_cast<int>(vertices.rows()); }
  int face_count() const { return static_cast<int>(face_offsets.size()) - 1; }
};

// Reads OBJ or PLY (ASCII or binary), keeping the file's vertex order and colours, or an XYZ
// point cloud (point_cloud_io.hpp); a file without faces is a point cloud.
// Throws hyojo::Error naming the file when it is missing, empty, unreadable or holds NaN/inf.
Mesh read_mesh(const std::string& path);

// Writes OBJ or PLY (by extension) atomically: a temporary file renamed over the target.
void write_mesh(const std::string& path, const Mesh& mesh, bool binary = true);

// Rejects NaN/inf coordinates; `what` names the source in the message.
void check_finite(const Eigen::Ref<const RowMatrixX3f>& vertices, const std::string& what);

}  // namespace hyojo

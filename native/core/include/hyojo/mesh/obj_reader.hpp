// The OBJ reader: one pass over the file's bytes (vertices with optional colours, polygon faces).
#pragma once
#include <string>

#include "hyojo/mesh/mesh.hpp"

namespace hyojo {

// Reads `v x y z [r g b]` and `f` lines (corners `v`, `v/vt`, `v//vn`, `v/vt/vn`, negative =
// relative), in file order; every other line (vt, vn, o, g, s, usemtl, comments) is skipped.
// Colours are kept when every vertex has them. Throws hyojo::Error naming the file (and the line)
// on a vertex that is not three finite numbers, a face corner that is not a vertex, a face of
// fewer than 3 corners or no vertices at all. Thread-safe (no shared state), unlike OpenMesh's.
Mesh read_obj(const std::string& path);

}  // namespace hyojo

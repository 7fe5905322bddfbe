// The PLY header, read and checked by Hyojo before OpenMesh parses the file: OpenMesh's reader
// crashes on a property before any element and never returns on some damaged element lines.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace hyojo {

struct PlyProperty {
  std::string name;
  int bytes = 0;               // a binary value's size (a list's values)
  bool integral = false;       // an integer type (a list's values)
  bool list = false;
  int count_bytes = 0;         // a list's count: its size in binary (always an integer type)
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;  // in the order of the file's rows
};

struct PlyHeader {
  std::string format;     // "ascii", "binary_little_endian" or "binary_big_endian"
  long long vertices = 0; // declared counts, compared with what OpenMesh reads
  long long faces = 0;
  long long rows = 0;     // all elements' rows: an ASCII body has one line each
  size_t header_bytes = 0;
  long long header_lines = 0;
  std::vector<PlyElement> elements;  // in file order
};

// Checks the header of a PLY file's bytes (`file_size` is the whole file's): the magic line, one
// known format, elements before their properties, known property types, x/y/z on the vertex,
// counts that fit an int, and a body long enough for the declared counts. Only the header needs
// to be in `head` (the first 64 KiB are enough). Throws hyojo::Error naming `what` and the line.
PlyHeader check_ply_header(const std::string& head, uint64_t file_size, const std::string& what);

}  // namespace hyojo

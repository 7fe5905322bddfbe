// OBJ parsing in one pass over the file's bytes with std::from_chars: a 13k-vertex face is about
// 1 MB of text, and a database has hundreds, so a general parser's per-line streams and its
// global lock (OpenMesh's readers are singletons) are most of a database's loading time.
#include "hyojo/mesh/obj_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "hyojo/error.hpp"

namespace hyojo {
namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

const char* skip_blanks(const char* p, const char* end) {
  while (p < end && blank(*p)) ++p;
  return p;
}

// The next word of the line [p, end): its end (p itself when there is none).
const char* word_end(const char* p, const char* end) {
  while (p < end && !blank(*p)) ++p;
  return p;
}

std::string read_bytes(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw Error(path + ": cannot be opened");
  std::string bytes;
  char buffer[1 << 16];
  for (size_t got; (got = std::fread(buffer, 1, sizeof buffer, f.get())) > 0;) bytes.append(buffer, got);
  if (std::ferror(f.get())) throw Error(path + ": cannot be read");
  return bytes;
}

// A face corner "v", "v/vt", "v//vn" or "v/vt/vn": the vertex number, 0 when it is not one.
long long corner_vertex(const char* p, const char* end) {
  long long value = 0;
  if (p < end && *p == '+') ++p;
  const auto [stop, ec] = std::from_chars(p, end, value);
  if (ec != std::errc() || stop == p || (stop < end && *stop != '/')) return 0;
  return value;
}

}  // namespace

Mesh read_obj(const std::string& path) {
  const std::string bytes = read_bytes(path);
  std::vector<float> points, colours;
  std::vector<int> offsets{0}, indices;
  long long vertex_lines = 0, readable = 0, line_no = 0, first_bad_line = 0;
  bool every_coloured = true;
  const char* p = bytes.data();
  const char* const file_end = p + bytes.size();
  while (p < file_end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(file_end - p)));
    if (!eol) eol = file_end;
    const char* line = skip_blanks(p, eol);
    p = eol + 1;
    ++line_no;
    if (eol - line < 2 || !blank(line[1])) continue;
    if (line[0] == 'v') {
      ++vertex_lines;
      float value[6];
      int count = 0;
      for (const char* q = skip_blanks(line + 1, eol); q < eol && count < 6; q = skip_blanks(q, eol)) {
        const char* stop = word_end(q, eol);
        if (*q == '+') ++q;  // from_chars takes no sign but '-'
        const auto [parsed, ec] = std::from_chars(q, stop, value[count]);
        if (ec != std::errc() || parsed != stop) break;
        ++count;
        q = stop;
      }
      const bool finite = count >= 3 && std::isfinite(value[0]) && std::isfinite(value[1]) && std::isfinite(value[2]);
      if (!finite) {
        if (!first_bad_line) first_bad_line = line_no;
        continue;
      }
      ++readable;
      points.insert(points.end(), value, value + 3);
      if (count == 6) colours.insert(colours.end(), value + 3, value + 6);
      else every_coloured = false;
    } else if (line[0] == 'f') {
      int corners = 0;
      for (const char* q = skip_blanks(line + 1, eol); q < eol; q = skip_blanks(q, eol)) {
        const char* stop = word_end(q, eol);
        const long long v = corner_vertex(q, stop);
        if (v == 0 || (v < 0 && -v > vertex_lines))
          throw Error(path + ": line " + std::to_string(line_no) + ": face corner '" + std::string(q, stop) +
                      "' is not a vertex number (OBJ counts vertices from 1)");
        if (v > static_cast<long long>(INT32_MAX))
          throw Error(path + ": line " + std::to_string(line_no) + ": face corner '" + std::string(q, stop) +
                      "' is past any vertex this file can have");
        indices.push_back(static_cast<int>(v > 0 ? v - 1 : vertex_lines + v));
        ++corners;
        q = stop;
      }
      if (corners < 3)
        throw Error(path + ": line " + std::to_string(line_no) + ": a face needs at least 3 corners, this has " +
                    std::to_string(corners));
      offsets.push_back(static_cast<int>(indices.size()));
    }
  }
  if (vertex_lines == 0) throw Error(path + ": holds no vertices");
  if (readable != vertex_lines)
    throw Error(path + ": " + std::to_string(vertex_lines) + " vertex lines but only " + std::to_string(readable) +
                " could be read: a coordinate is NaN, infinite or not a number (first at line " +
                std::to_string(first_bad_line) + ")");
  const int n = static_cast<int>(readable);
  const int highest = indices.empty() ? -1 : *std::max_element(indices.begin(), indices.end());
  if (highest >= n)
    throw Error(path + ": a face uses vertex " + std::to_string(highest + 1) + " but the file has " +
                std::to_string(n) + " vertices");
  Mesh mesh;
  mesh.vertices = Eigen::Map<const RowMatrixX3f>(points.data(), n, 3);
  if (every_coloured) mesh.colors = Eigen::Map<const RowMatrixX3f>(colours.data(), n, 3);
  mesh.face_offsets = std::move(offsets);
  mesh.face_indices = std::move(indices);
  return mesh;
}

}  // namespace hyojo

// PLY header validation ahead of OpenMesh (see ply_header.hpp).
#include "hyojo/mesh/ply_header.hpp"

#include <climits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "hyojo/error.hpp"

namespace hyojo {
namespace {

// Bytes of each PLY scalar type in a binary body.
const std::map<std::string, int>& scalar_sizes() {
  static const std::map<std::string, int> sizes = {
      {"char", 1},  {"int8", 1},   {"uchar", 1}, {"uint8", 1},   {"short", 2},   {"int16", 2},
      {"ushort", 2}, {"uint16", 2}, {"int", 4},   {"int32", 4},   {"uint", 4},    {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  return sizes;
}
bool is_integral(const std::string& type) {
  return type != "float" && type != "float32" && type != "double" && type != "float64";
}

struct Element : PlyElement {
  long long fixed_bytes = 0;  // binary: scalars plus list counts, the least a row can take
  std::set<std::string> names;
};

}  // namespace

PlyHeader check_ply_header(const std::string& head, uint64_t file_size, const std::string& what) {
  PlyHeader header;
  std::vector<Element> elements;
  size_t pos = 0;
  int line_no = 0;
  bool ended = false;
  auto fail = [&](const std::string& why) -> void {
    throw Error(what + ": damaged PLY header (line " + std::to_string(line_no) + ": " + why + ")");
  };
  while (!ended) {
    const size_t eol = head.find('\n', pos);
    ++line_no;
    if (eol == std::string::npos) fail("no end_header in the first " + std::to_string(head.size()) + " bytes");
    std::string line = head.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (line_no == 1) {
      if (line != "ply") fail("the file must start with the line 'ply'");
      continue;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    std::vector<std::string> rest;
    for (std::string w; words >> w;) rest.push_back(w);
    if (keyword == "format") {
      if (!header.format.empty() || !elements.empty()) fail("'format' must come once, before the elements");
      if (rest.size() != 2 || (rest[0] != "ascii" && rest[0] != "binary_little_endian" &&
                               rest[0] != "binary_big_endian") || rest[1] != "1.0")
        fail("unknown format '" + line + "'");
      header.format = rest[0];
    } else if (keyword == "element") {
      if (header.format.empty()) fail("'element' before 'format'");
      if (rest.size() != 2 || rest[1].empty() || rest[1].size() > 10 ||
          rest[1].find_first_not_of("0123456789") != std::string::npos || std::stoll(rest[1]) > INT_MAX)
        fail("'" + line + "' needs a name and a count from 0 to " + std::to_string(INT_MAX));
      for (const Element& e : elements)
        if (e.name == rest[0]) fail("element '" + rest[0] + "' appears twice");
      Element e;
      e.name = rest[0];
      e.count = std::stoll(rest[1]);
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) fail("'property' before any 'element'");
      Element& e = elements.back();
      const auto& sizes = scalar_sizes();
      PlyProperty property;
      if (!rest.empty() && rest[0] == "list") {
        if (rest.size() != 4 || !sizes.count(rest[1]) || !sizes.count(rest[2]) || !is_integral(rest[1]))
          fail("'" + line + "' must be 'property list COUNT_TYPE VALUE_TYPE NAME' with an integer count type");
        property.list = true;
        property.count_bytes = sizes.at(rest[1]);
        property.count_signed = rest[1][0] != 'u';
        property.bytes = sizes.at(rest[2]);
        property.integral = is_integral(rest[2]);
        property.name = rest[3];
        e.fixed_bytes += property.count_bytes;
      } else {
        if (rest.size() != 2 || !sizes.count(rest[0])) fail("'" + line + "' must be 'property TYPE NAME' with a known type");
        property.bytes = sizes.at(rest[0]);
        property.integral = is_integral(rest[0]);
        property.name = rest[1];
        e.fixed_bytes += property.bytes;
      }
      if (!e.names.insert(property.name).second)
        fail("property '" + property.name + "' appears twice in element '" + e.name + "'");
      e.properties.push_back(property);
    } else if (keyword == "end_header") {
      ended = true;
    } else {
      fail("unknown keyword '" + keyword + "'");
    }
  }
  header.header_bytes = pos;
  header.header_lines = line_no;
  if (header.format.empty()) fail("no 'format' line");
  long long least_body = 0;
  bool has_vertex = false;
  for (const Element& e : elements) {
    if (e.properties.empty() && e.count > 0) fail("element '" + e.name + "' has no properties");
    // An ASCII row takes at least one character and one separator per property.
    const long long row = header.format == "ascii" ? 2LL * static_cast<long long>(e.properties.size()) : e.fixed_bytes;
    least_body += e.count * row;
    header.rows += e.count;
    if (e.name == "vertex") {
      has_vertex = true;
      header.vertices = e.count;
      for (const char* c : {"x", "y", "z"})
        if (!e.names.count(c)) fail("the vertex element lacks property '" + std::string(c) + "'");
    } else if (e.name == "face") {
      header.faces = e.count;
    }
  }
  if (!has_vertex) fail("no 'element vertex'");
  header.elements.assign(elements.begin(), elements.end());
  const uint64_t body = file_size - std::min<uint64_t>(file_size, header.header_bytes);
  // The last ASCII row may lack its newline.
  if (static_cast<uint64_t>(least_body) > body + (header.format == "ascii" ? 1 : 0))
    throw Error(what + ": truncated PLY file (the header declares " + std::to_string(header.vertices) +
                " vertices and " + std::to_string(header.faces) + " faces, which need at least " +
                std::to_string(least_body) + " bytes, but " + std::to_string(body) + " follow the header)");
  return header;
}

}  // namespace hyojo

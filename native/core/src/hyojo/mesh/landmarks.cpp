// Landmark readers: a small JSON parser for the face-database shape, MeshLab .pp XML and CSV.
#include "hyojo/mesh/landmarks.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "hyojo/error.hpp"
#include "hyojo/units.hpp"

namespace hyojo {

int Landmarks::find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

Eigen::Vector3d Landmarks::point(const std::string& name, const std::string& what) const {
  const int i = find(name);
  if (i < 0) throw Error(what + ": landmark '" + name + "' is missing");
  return points.row(i).transpose().cast<double>();
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the landmark file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Recursive-descent reader for the JSON subset the landmark files use (objects, arrays, strings,
// numbers, true/false/null); values other than the ones we need are skipped.
class JsonReader {
 public:
  JsonReader(const std::string& text, const std::string& what) : s_(text), what_(what) {}

  void parse(Landmarks& out) {
    ws();
    object_members([&](const std::string& key) {
      if (key == "units") {
        out.units = string();
        out.units_declared = true;
      } else if (key == "points") {
        points(out);
      } else {
        skip_value();
      }
    });
    ws();
    if (p_ != s_.size()) fail("unexpected text after the top-level object");
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw Error(what_ + ": invalid landmark JSON at byte " + std::to_string(p_) + ": " + why);
  }
  char peek() const { return p_ < s_.size() ? s_[p_] : '\0'; }
  void ws() { while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_; }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++p_;
  }
  std::string string() {
    expect('"');
    std::string r;
    while (p_ < s_.size() && s_[p_] != '"') {
      char c = s_[p_++];
      if (c == '\\') {
        if (p_ >= s_.size()) fail("unterminated escape");
        const char e = s_[p_++];
        switch (e) {
          case 'n': r += '\n'; break;
          case 't': r += '\t'; break;
          case 'r': r += '\r'; break;
          case 'b': r += '\b'; break;
          case 'f': r += '\f'; break;
          case 'u':  // names are ASCII; keep going on anything else
            if (s_.size() - p_ < 4) fail("unterminated \\u escape");
            p_ += 4;
            r += '?';
            break;
          default: r += e;
        }
      } else {
        r += c;
      }
    }
    expect('"');
    return r;
  }
  double number() {
    const char* begin = s_.c_str() + p_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) fail("expected a number");
    p_ += static_cast<size_t>(end - begin);
    return v;
  }
  // Reads `{ "key": value, ... }`, calling read_value(key) with the position at each value.
  // A key twice is an error: which of the two was meant cannot be known.
  template <class ReadValue>
  void object_members(ReadValue read_value) {
    expect('{');
    std::set<std::string> keys;
    bool first = true;
    while (true) {
      ws();
      if (peek() == '}') { ++p_; break; }
      if (!first) { expect(','); ws(); }
      first = false;
      const size_t key_at = p_;
      const std::string key = string();
      if (!keys.insert(key).second) {
        p_ = key_at;
        fail("the key \"" + key + "\" appears twice");
      }
      ws();
      expect(':');
      ws();
      read_value(key);
    }
  }
  void points(Landmarks& out) {
    std::vector<float> xyz;
    object_members([&](const std::string& name) {
      expect('[');
      for (int k = 0; k < 3; ++k) {
        ws();
        if (k) { expect(','); ws(); }
        if (peek() == 'n' || peek() == 'N') fail("landmark '" + name + "' has a non-numeric coordinate");
        xyz.push_back(static_cast<float>(number()));
      }
      ws();
      if (peek() != ']') fail("landmark '" + name + "' must have exactly 3 coordinates");
      ++p_;
      out.names.push_back(name);
    });
    out.points.resize(static_cast<Eigen::Index>(out.names.size()), 3);
    for (size_t i = 0; i < xyz.size(); ++i) out.points.data()[i] = xyz[i];
  }
  // Values we do not need are skipped to a bounded depth, so a file of nested brackets cannot
  // overflow the stack.
  static constexpr int kMaxDepth = 64;
  void skip_value(int depth = 0) {
    ws();
    const char c = peek();
    if (c == '"') { string(); return; }
    if (c == '{' || c == '[') {
      if (depth >= kMaxDepth) fail("values nested deeper than " + std::to_string(kMaxDepth) + " levels");
      const char close = c == '{' ? '}' : ']';
      ++p_;
      bool first = true;
      while (true) {
        ws();
        if (peek() == close) { ++p_; return; }
        if (!first) { expect(','); ws(); }
        first = false;
        if (close == '}') { string(); ws(); expect(':'); }
        skip_value(depth + 1);
      }
    }
    if (s_.compare(p_, 4, "true") == 0 || s_.compare(p_, 4, "null") == 0) { p_ += 4; return; }
    if (s_.compare(p_, 5, "false") == 0) { p_ += 5; return; }
    number();
  }

  const std::string& s_;
  std::string what_;
  size_t p_ = 0;
};

// An adult's pupils are about 6 cm apart: 3-15 reads as cm, 30-150 as mm, anything else as neither ("").
std::string units_of_pupil_distance(double d) {
  if (d >= 3.0 && d <= 15.0) return "cm";
  if (d >= 30.0 && d <= 150.0) return "mm";
  return "";
}

void finish(Landmarks& lm, const std::string& what) {
  validate_landmarks(lm, what);
  if (lm.units_declared) {
    lm.units = lower(lm.units);
    if (lm.units != "cm" && lm.units != "mm")
      throw Error(what + ": units '" + lm.units + "' are not supported (use \"cm\" or \"mm\")");
    // Declared units must agree with the face's size where the pupils tell it: a file that says
    // mm but holds cm would make every later distance ten times off.
    if (lm.find("pupil_right") >= 0 && lm.find("pupil_left") >= 0) {
      const double d = (lm.point("pupil_left", what) - lm.point("pupil_right", what)).norm();
      const std::string sized = units_of_pupil_distance(d);
      if (!sized.empty() && sized != lm.units)
        throw Error(what + ": declares units '" + lm.units + "' but its pupils are " + std::to_string(d) +
                    " apart, which is " + sized + "; fix \"units\" or the coordinates");
    }
  } else {
    lm.units = detect_units(lm, what);
  }
}

}  // namespace

Landmarks parse_landmarks_json(const std::string& text, const std::string& what) {
  Landmarks lm;
  JsonReader(text, what).parse(lm);
  if (lm.names.empty()) throw Error(what + ": no \"points\" in the landmark JSON");
  finish(lm, what);
  return lm;
}

namespace {

// MeshLab's picked-points XML, read by a scanner that looks at each character a bounded number
// of times (std::regex recurses once per character and overflows the stack on a long attribute).
struct PpPoint {
  std::map<std::string, std::string> attributes;  // lower-case names
};

bool starts_tag(const std::string& text, size_t at, const char* tag) {
  const size_t n = std::strlen(tag);
  if (text.size() - at < n + 1) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(text[at + i])) != tag[i]) return false;
  const char after = text[at + n];
  return std::isspace(static_cast<unsigned char>(after)) || after == '>' || after == '/';
}

// Attributes name="value" between `begin` and `end` (the tag's '>'); other text is skipped.
std::map<std::string, std::string> pp_attributes(const std::string& text, size_t begin, size_t end) {
  std::map<std::string, std::string> out;
  size_t p = begin;
  auto is_name = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  while (p < end) {
    if (!is_name(text[p])) { ++p; continue; }
    const size_t name_begin = p;
    while (p < end && is_name(text[p])) ++p;
    const std::string name = lower(text.substr(name_begin, p - name_begin));
    while (p < end && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
    if (p >= end || text[p] != '=') continue;
    ++p;
    while (p < end && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
    if (p >= end || text[p] != '"') continue;
    const size_t close = static_cast<size_t>(std::find(text.begin() + p + 1, text.begin() + end, '"') - text.begin());
    if (close >= end) break;
    out[name] = text.substr(p + 1, close - p - 1);
    p = close + 1;
  }
  return out;
}

}  // namespace

Landmarks parse_landmarks_pp(const std::string& text, const std::string& what) {
  Landmarks lm;
  std::vector<float> xyz;
  for (size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at + 1)) {
    size_t tag = at + 1;
    while (tag < text.size() && std::isspace(static_cast<unsigned char>(text[tag]))) ++tag;
    if (!starts_tag(text, tag, "point")) continue;
    const size_t close = text.find('>', tag);
    if (close == std::string::npos) throw Error(what + ": a <point> tag is not closed");
    const auto attrs = pp_attributes(text, tag + 5, close);
    auto get = [&](const char* key) { const auto it = attrs.find(key); return it == attrs.end() ? nullptr : &it->second; };
    const std::string name = get("name") ? *get("name") : std::string();
    double v[3];
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const std::string* value = get(axes[k]);
      if (!value)
        throw Error(what + ": a <point> (" + (name.empty() ? std::string("unnamed") : name) + ") lacks x, y or z");
      char* end = nullptr;
      v[k] = std::strtod(value->c_str(), &end);
      if (end == value->c_str()) throw Error(what + ": point '" + name + "' has a non-numeric " + axes[k]);
    }
    if (get("active") && *get("active") == "0") continue;  // MeshLab keeps unticked points in the file
    lm.names.push_back(name);
    for (double c : v) xyz.push_back(static_cast<float>(c));
    at = close;
  }
  if (lm.names.empty()) throw Error(what + ": no <point> elements in the picked-points file");
  lm.points.resize(lm.size(), 3);
  for (size_t i = 0; i < xyz.size(); ++i) lm.points.data()[i] = xyz[i];
  finish(lm, what);
  return lm;
}

Landmarks parse_landmarks_csv(const std::string& text, const std::string& what) {
  Landmarks lm;
  std::vector<float> xyz;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\"");
      const auto e = cell.find_last_not_of(" \t\"");
      cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
    }
    if (cells.size() != 4)
      throw Error(what + ": line " + std::to_string(line_no) + " must be name,x,y,z");
    double v[3];
    bool numeric = true;
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(cells[k + 1].c_str(), &end);
      if (cells[k + 1].empty() || *end != '\0') numeric = false;
    }
    if (!numeric) {
      if (lm.names.empty() && xyz.empty()) continue;  // a header line
      throw Error(what + ": line " + std::to_string(line_no) + " (" + cells[0] + ") has a non-numeric coordinate");
    }
    lm.names.push_back(cells[0]);
    for (double c : v) xyz.push_back(static_cast<float>(c));
  }
  if (lm.names.empty()) throw Error(what + ": no landmarks in the CSV file");
  lm.points.resize(lm.size(), 3);
  for (size_t i = 0; i < xyz.size(); ++i) lm.points.data()[i] = xyz[i];
  finish(lm, what);
  return lm;
}

Landmarks read_landmarks(const std::string& path) {
  const std::string text = read_text(path);
  const std::string l = lower(path);
  auto ends = [&](const std::string& e) { return l.size() >= e.size() && l.compare(l.size() - e.size(), e.size(), e) == 0; };
  if (ends(".json")) return parse_landmarks_json(text, path);
  if (ends(".pp")) return parse_landmarks_pp(text, path);
  if (ends(".csv")) return parse_landmarks_csv(text, path);
  throw Error(path + ": unknown landmark format (expected .json, .pp or .csv)");
}

std::string detect_units(const Landmarks& lm, const std::string& what) {
  const Eigen::Vector3d r = lm.point("pupil_right", what + " (needed to detect units)");
  const Eigen::Vector3d l = lm.point("pupil_left", what + " (needed to detect units)");
  const double d = (l - r).norm();
  const std::string units = units_of_pupil_distance(d);
  if (!units.empty()) return units;
  throw Error(what + ": inter-pupil distance " + std::to_string(d) +
              " fits neither cm (about 6) nor mm (about 60); declare the units");
}

double cm_per_unit(const std::string& units, const std::string& what) {
  if (units == "cm") return 1.0;
  if (units == "mm") return 1.0 / kMillimetresPerCentimetre;
  throw Error(what + ": units '" + units + "' are not supported (use \"cm\" or \"mm\")");
}

void validate_landmarks(const Landmarks& lm, const std::string& what) {
  if (lm.points.rows() != lm.size()) throw Error(what + ": landmark names and points differ in count");
  std::set<std::string> seen;
  for (int i = 0; i < lm.size(); ++i) {
    if (lm.names[i].empty()) throw Error(what + ": landmark " + std::to_string(i) + " has no name");
    if (!seen.insert(lm.names[i]).second) throw Error(what + ": landmark '" + lm.names[i] + "' appears twice");
    if (!lm.points.row(i).allFinite()) throw Error(what + ": landmark '" + lm.names[i] + "' is not finite");
  }
}

}  // namespace hyojo

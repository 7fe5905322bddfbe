// Landmark readers: a small JSON parser for the face-database shape, MeshLab .pp XML and CSV.
#include "hyojo/mesh/landmarks.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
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
          case 'u': p_ += 4; r += '?'; break;  // names are ASCII; keep going on anything else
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
  template <class ReadValue>
  void object_members(ReadValue read_value) {
    expect('{');
    bool first = true;
    while (true) {
      ws();
      if (peek() == '}') { ++p_; break; }
      if (!first) { expect(','); ws(); }
      first = false;
      const std::string key = string();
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
  void skip_value() {
    ws();
    const char c = peek();
    if (c == '"') { string(); return; }
    if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++p_;
      bool first = true;
      while (true) {
        ws();
        if (peek() == close) { ++p_; return; }
        if (!first) { expect(','); ws(); }
        first = false;
        if (close == '}') { string(); ws(); expect(':'); }
        skip_value();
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

void finish(Landmarks& lm, const std::string& what) {
  validate_landmarks(lm, what);
  if (lm.units_declared) {
    lm.units = lower(lm.units);
    if (lm.units != "cm" && lm.units != "mm")
      throw Error(what + ": units '" + lm.units + "' are not supported (use \"cm\" or \"mm\")");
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

Landmarks parse_landmarks_pp(const std::string& text, const std::string& what) {
  Landmarks lm;
  std::vector<float> xyz;
  static const std::regex point_tag(R"(<\s*point\b([^>]*)>)", std::regex::icase);
  static const std::regex attribute(R"(([A-Za-z_]+)\s*=\s*"([^"]*)\")");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), point_tag); it != std::sregex_iterator(); ++it) {
    const std::string attrs = (*it)[1];
    std::string name, active = "1";
    double v[3];
    bool have[3] = {false, false, false};
    for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), attribute); a != std::sregex_iterator(); ++a) {
      const std::string key = lower((*a)[1]);
      const std::string value = (*a)[2];
      const int k = key == "x" ? 0 : key == "y" ? 1 : key == "z" ? 2 : -1;
      if (k >= 0) {
        char* end = nullptr;
        v[k] = std::strtod(value.c_str(), &end);
        if (end == value.c_str()) throw Error(what + ": point '" + name + "' has a non-numeric " + key);
        have[k] = true;
      } else if (key == "name") {
        name = value;
      } else if (key == "active") {
        active = value;
      }
    }
    if (!have[0] || !have[1] || !have[2])
      throw Error(what + ": a <point> (" + (name.empty() ? std::string("unnamed") : name) + ") lacks x, y or z");
    if (active == "0") continue;  // MeshLab keeps unticked points in the file
    lm.names.push_back(name);
    for (double c : v) xyz.push_back(static_cast<float>(c));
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
  if (d >= 3.0 && d <= 15.0) return "cm";
  if (d >= 30.0 && d <= 150.0) return "mm";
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

// XYZ point-cloud text files, and the checks a point cloud passes before registration.
#include "hyojo/mesh/point_cloud_io.hpp"

#include <Eigen/Eigenvalues>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "hyojo/error.hpp"

namespace hyojo {
namespace {

// A cloud is "on a plane" when its thinnest direction spreads less than this share of its widest:
// a face is about half as deep as it is wide, a flat board scanned with 0.1 mm noise a thousandth.
constexpr double kFlatnessRatio = 0.01;

// The numbers on one line, parsed with strtod (which also accepts "nan" and "inf", caught later);
// false when a word is not a number.
bool parse_numbers(const char* begin, const char* end, std::vector<double>& out) {
  out.clear();
  const char* p = begin;
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p >= end) break;
    char* stop = nullptr;
    const double v = std::strtod(p, &stop);
    if (stop == p || stop > end || (stop < end && !std::isspace(static_cast<unsigned char>(*stop)) && *stop != ','))
      return false;
    out.push_back(v);
    p = stop;
    if (p < end && *p == ',') ++p;
  }
  return true;
}

}  // namespace

Mesh read_xyz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot be opened");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<float> points, colours;
  std::vector<double> row;
  size_t columns = 0;
  long long line_no = 0;
  double colour_max = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    ++line_no;
    const char* begin = text.data() + pos;
    const char* end = text.data() + eol;
    pos = eol + 1;
    while (begin < end && std::isspace(static_cast<unsigned char>(*begin))) ++begin;
    if (begin == end || *begin == '#') continue;
    // The line's name for a message, built only when one is thrown (not once a line of a large scan).
    const auto where = [&] { return path + ": line " + std::to_string(line_no); };
    if (!parse_numbers(begin, end, row)) throw Error(where() + ": not a row of numbers (x y z or x y z r g b)");
    if (row.size() != 3 && row.size() != 6)
      throw Error(where() + ": " + std::to_string(row.size()) + " numbers; a point is x y z or x y z r g b");
    if (columns == 0) columns = row.size();
    if (row.size() != columns)
      throw Error(where() + ": " + std::to_string(row.size()) + " numbers but the rows before have " +
                  std::to_string(columns));
    for (size_t k = 0; k < row.size(); ++k)
      if (!std::isfinite(row[k]))
        throw Error(where() + ": a " + (k < 3 ? "coordinate" : "colour") + " is NaN or infinite; fix or remove the row");
    for (size_t k = 3; k < row.size(); ++k) {
      if (row[k] < 0 || row[k] > 255) {
        std::ostringstream value;
        value << row[k];
        throw Error(where() + ": colour " + value.str() + " is out of range (use 0-255 or 0-1)");
      }
      colour_max = std::max(colour_max, row[k]);
    }
    for (int k = 0; k < 3; ++k) points.push_back(static_cast<float>(row[k]));
    for (size_t k = 3; k < row.size(); ++k) colours.push_back(static_cast<float>(row[k]));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(points.size() / 3);
  if (n == 0) throw Error(path + ": holds no points");
  Mesh cloud;
  cloud.vertices = Eigen::Map<const RowMatrixX3f>(points.data(), n, 3);
  if (columns == 6) {
    // Colours are 0-1 when no value is above 1, else 0-255 (a 0-255 file of all 0s and 1s is
    // black either way).
    cloud.colors = Eigen::Map<const RowMatrixX3f>(colours.data(), n, 3);
    if (colour_max > 1) cloud.colors /= 255.f;
  }
  return cloud;
}

void check_point_cloud(const Mesh& cloud, const std::string& what) {
  const Eigen::Index n = cloud.vertices.rows();
  if (n < kMinPointCloudPoints)
    throw Error(what + " is a point cloud of " + std::to_string(n) + " points; registration needs at least " +
                std::to_string(kMinPointCloudPoints) + " (a whole face scan)");
  check_finite(cloud.vertices, what);
  if (cloud.colors.rows() == n)
    for (Eigen::Index i = 0; i < n; ++i)
      if ((cloud.colors.row(i).array() < 0).any() || (cloud.colors.row(i).array() > 1).any())
        throw Error(what + ": point " + std::to_string(i) + " has a colour out of range (use 0-255 or 0-1)");
  const RowMatrixXd V = cloud.vertices.cast<double>();
  const Eigen::RowVector3d mean = V.colwise().mean();
  const RowMatrixXd centred = V.rowwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(centred.transpose() * centred / static_cast<double>(n));
  const Eigen::Vector3d spread = eigen.eigenvalues().cwiseMax(0).cwiseSqrt();  // increasing
  if (spread(0) < kFlatnessRatio * spread(2)) {
    std::ostringstream why;
    why << what << ": all points lie on a plane (" << spread(0) << " across it against " << spread(2)
        << " along it): this is no face scan; check the file's columns";
    throw Error(why.str());
  }
}

}  // namespace hyojo

// Point clouds as scanners write them: XYZ text files, and the checks any cloud (a PLY or OBJ
// without faces too) passes before it is registered.
#pragma once
#include <string>

#include "hyojo/mesh/mesh.hpp"

namespace hyojo {

// A point cloud registers only with this many points: fewer do not cover a face at the spacing
// the plane fits and the ICP need (a 1 mm scan of a face has about 50,000).
constexpr int kMinPointCloudPoints = 1000;

// Reads an XYZ text file: one point a line, `x y z` or `x y z r g b`, the same on every line;
// colours 0-255 or 0-1 (the file's largest value tells which); blank lines and lines starting
// with '#' are skipped. Throws hyojo::Error naming the file and line on a row that is not numbers,
// has NaN/inf, another column count or colours out of range.
Mesh read_xyz(const std::string& path);

// A cloud fit to register: at least kMinPointCloudPoints points, finite, not all on one plane,
// colours in 0..1. Throws hyojo::Error starting with `what`. Registration calls it on a scan
// without faces; reading does not, since a few points are a valid file.
void check_point_cloud(const Mesh& cloud, const std::string& what);

}  // namespace hyojo

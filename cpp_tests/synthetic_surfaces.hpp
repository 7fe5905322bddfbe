// Synthetic surfaces and landmarks for the registration tests: UV spheres and ellipsoids about
// face-sized in centimetres, face-like landmarks, and temporary files.
#pragma once
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "hyojo/mesh/landmarks.hpp"
#include "hyojo/mesh/mesh.hpp"

namespace hyojo::test_data {

inline Landmarks face_landmarks() {
  Landmarks lm;
  lm.names = {"pupil_right", "pupil_left", "glabella", "subnasale", "lm30", "lm48", "lm54", "lm08"};
  lm.points.resize(8, 3);
  lm.points << -3.2f, 3.0f, 9.0f, 3.2f, 3.0f, 9.0f, 0.0f, 4.0f, 11.0f, 0.0f, -1.5f, 11.5f, 0.0f, 0.5f, 13.0f,
      -2.5f, -4.0f, 10.0f, 2.5f, -4.0f, 10.0f, 0.0f, -8.0f, 9.0f;
  lm.units = "cm";
  return lm;
}

inline Eigen::Matrix3d rotation(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A UV sphere (quads + triangle caps) of radius 1 centred at the origin.
inline Mesh sphere(int rings, int segments, const Eigen::Vector3d& radii = Eigen::Vector3d::Ones()) {
  Mesh m;
  std::vector<Eigen::Vector3f> v;
  v.emplace_back(0.f, static_cast<float>(radii.y()), 0.f);
  for (int r = 1; r < rings; ++r) {
    const double th = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * M_PI * s / segments;
      v.emplace_back(static_cast<float>(radii.x() * std::sin(th) * std::cos(ph)),
                     static_cast<float>(radii.y() * std::cos(th)),
                     static_cast<float>(radii.z() * std::sin(th) * std::sin(ph)));
    }
  }
  v.emplace_back(0.f, static_cast<float>(-radii.y()), 0.f);
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(i) = v[i].transpose();
  auto id = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  auto add = [&](std::initializer_list<int> f) {
    for (int i : f) m.face_indices.push_back(i);
    m.face_offsets.push_back(static_cast<int>(m.face_indices.size()));
  };
  const int last = static_cast<int>(v.size()) - 1;
  for (int s = 0; s < segments; ++s) add({0, id(1, s + 1), id(1, s)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) add({id(r, s), id(r, s + 1), id(r + 1, s + 1), id(r + 1, s)});
  for (int s = 0; s < segments; ++s) add({last, id(rings - 1, s), id(rings - 1, s + 1)});
  return m;
}

inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(HYOJO_TEST_TMPDIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

inline const Eigen::Vector3d kRadii(1.15, 0.85, 1.0);  // rigid motions of the start shape show on its surface


// The ellipsoid (cm) the next tests deform, in a rings x segments topology.
inline Mesh ellipsoid(int rings, int segments) {
  Mesh m = sphere(rings, segments, kRadii);
  m.vertices *= 11.f;
  return m;
}

// face_landmarks() moved onto the ellipsoid's surface, so that they move with it.
inline Landmarks landmarks_on_ellipsoid() {
  Landmarks lm = face_landmarks();
  for (Eigen::Index k = 0; k < lm.points.rows(); ++k)
    lm.points.row(k) /= (lm.points.row(k).array() / (11.0 * kRadii.transpose().cast<float>().array())).matrix().norm();
  return lm;
}

// A bump on the ellipsoid's front, as a displacement of point p.
inline Eigen::Vector3d front_bump(const Eigen::Vector3d& p) {
  return p.normalized() * 0.8 * std::exp(-(p - Eigen::Vector3d(0, 0, 11)).squaredNorm() / 30.0);
}

// `n` points evenly spread (a Fibonacci spiral) over the cap of a sphere of `radius` about the
// origin that faces +z, out to `cap_deg` from the pole: a scanner's view of a rounded surface.
inline Mesh sphere_cap_cloud(int n, double radius, double cap_deg = 70) {
  Mesh m;
  m.vertices.resize(n, 3);
  const double lowest = std::cos(cap_deg * M_PI / 180.0), golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (1.0 - lowest) * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    m.vertices.row(i) << static_cast<float>(radius * r * std::cos(phi)), static_cast<float>(radius * r * std::sin(phi)),
        static_cast<float>(radius * z);
  }
  return m;
}

}  // namespace hyojo::test_data

// Biharmonic surface warps: what touches only in space moves apart.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hyojo/error.hpp"
#include "hyojo/scan/surface_warp.hpp"

#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

TEST(SurfaceWarp, SeparatesWhatTouchesOnlyInSpace) {
  // A 21 x 21 grid cut along its middle row (two sheets 1e-3 apart, like closed lips): values
  // pulling the two edges apart must not leak across the cut, and the field fades with decay.
  Mesh m;
  const int w = 21, h = 11;
  std::vector<Eigen::Vector3f> v;
  for (int sheet = 0; sheet < 2; ++sheet)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        v.emplace_back(static_cast<float>(x), sheet == 0 ? static_cast<float>(y - h + 1) - 1e-3f
                                                         : static_cast<float>(y), 0.f);
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(i) = v[i].transpose();
  auto id = [&](int sheet, int x, int y) { return sheet * w * h + y * w + x; };
  for (int sheet = 0; sheet < 2; ++sheet)
    for (int y = 0; y + 1 < h; ++y)
      for (int x = 0; x + 1 < w; ++x) {
        for (int i : {id(sheet, x, y), id(sheet, x + 1, y), id(sheet, x + 1, y + 1), id(sheet, x, y + 1)})
          m.face_indices.push_back(i);
        m.face_offsets.push_back(static_cast<int>(m.face_indices.size()));
      }
  const int lower_edge = id(0, 10, h - 1), upper_edge = id(1, 10, 0);
  RowMatrixXd values(2, 3);
  values << 0, -2, 0, 0, 3, 0;
  const RowMatrixXd f = biharmonic_interpolate(m, m.vertex_count(), {lower_edge, upper_edge}, values);
  EXPECT_NEAR(f(lower_edge, 1), -2.0, 1e-3);
  EXPECT_NEAR(f(upper_edge, 1), 3.0, 1e-3);
  EXPECT_LT(f(id(0, 11, h - 1), 1), -1.5);  // the neighbour on its own sheet follows
  EXPECT_GT(f(id(1, 11, 0), 1), 2.5);
  const RowMatrixXd faded = biharmonic_interpolate(m, m.vertex_count(), {lower_edge, upper_edge}, values, 3.0);
  EXPECT_NEAR(faded(upper_edge, 1), 3.0, 1e-2);
  EXPECT_LT(std::abs(faded(id(1, 10, h - 1), 1)), 0.05);  // ten edges away
  EXPECT_GT(std::abs(f(id(1, 10, h - 1), 1)), 1.0);      // without decay it does not fade
  EXPECT_THROW(biharmonic_interpolate(m, m.vertex_count(), {m.vertex_count()}, values.topRows(1)), Error);
}

TEST(SurfaceWarp, GarroteDropsNoiseAndKeepsMotion) {
  RowMatrixXd offsets(4, 3);
  offsets << 0.1, 0, 0,  // shorter than the noise: gone
      0, 0.4, 0,         // twice the noise: 1 - 1/4 of it stays
      0, 0, 2.0,         // long, but its surface did not move (gate 0)
      0.3, 0.4, 0;       // 2.5 x the noise, half gated
  const std::vector<bool> moved = garrote(offsets, 0.2, {1.0, 1.0, 0.0, 0.5});
  EXPECT_EQ(moved, (std::vector<bool>{false, true, false, true}));
  EXPECT_EQ(offsets.row(0).norm(), 0.0);
  EXPECT_NEAR(offsets(1, 1), 0.4 * 0.75, 1e-12);
  EXPECT_EQ(offsets.row(2).norm(), 0.0);
  EXPECT_NEAR(offsets.row(3).norm(), 0.5 * (1 - 0.04 / 0.25) * 0.5, 1e-12);
}

TEST(SurfaceWarp, AddsTheFieldToTheShapeAndItsLandmarks) {
  const Mesh m = sphere(12, 24);
  WarpedShape shape{m.vertices.cast<double>(), RowMatrixXd(2, 3)};
  shape.landmarks << 0, 1, 0, 0, -1, 0;
  const RowMatrixXd before = shape.vertices;
  RowMatrixXd offsets(2, 3);
  offsets << 0.1, 0, 0, 0, 0, -0.2;
  const std::vector<int> vertices = {0, m.vertex_count() - 1};  // the poles
  add_surface_warp(m, vertices, offsets, 0.0, shape);
  EXPECT_LT((shape.vertices.row(0) - before.row(0) - offsets.row(0)).norm(), 1e-3);
  EXPECT_LT((shape.landmarks.row(1) - Eigen::RowVector3d(0, -1, -0.2)).norm(), 1e-3);
}

TEST(SurfaceWarp, AKeptFactorisationServesOnlyItsOwnSystem) {
  // The factorisation is kept between calls for the same system (a template and its landmark
  // vertices): a repeat gives the same bits, new values on the same vertices are met, and other
  // vertices or decays (other systems, more of them than are kept) are not served a wrong one.
  const Mesh m = ellipsoid(16, 32);
  const int n = m.vertex_count();
  RowMatrixXd values(3, 3), other(3, 3);
  values << 0.1, 0, 0, 0, -0.2, 0, 0, 0, 0.3;
  other << -0.3, 0.1, 0, 0, 0, 0.2, 0.1, 0.1, 0.1;
  const std::vector<int> at = {3, n / 2, n - 5}, elsewhere = {7, n / 3, n - 9};
  const RowMatrixXd first = biharmonic_interpolate(m, n, at, values);
  for (int round = 0; round < 2; ++round) {
    EXPECT_TRUE((biharmonic_interpolate(m, n, at, values).array() == first.array()).all());
    const RowMatrixXd moved = biharmonic_interpolate(m, n, at, other);
    const RowMatrixXd shifted = biharmonic_interpolate(m, n, elsewhere, values);
    const RowMatrixXd faded = biharmonic_interpolate(m, n, at, values, 2.0);
    for (size_t k = 0; k < at.size(); ++k) {
      EXPECT_LT((moved.row(at[k]) - other.row(k)).norm(), 1e-3 * other.row(k).norm()) << k;
      EXPECT_LT((shifted.row(elsewhere[k]) - values.row(k)).norm(), 1e-3 * values.row(k).norm()) << k;
      EXPECT_LT((faded.row(at[k]) - values.row(k)).norm(), 1e-2 * values.row(k).norm()) << k;
    }
    EXPECT_GT((faded - first).norm(), 1e-3 * first.norm());  // the decay changes the system
  }
}

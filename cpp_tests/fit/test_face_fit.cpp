// Surface transfer: points are bound to the closest point of the right triangle, values follow.
#include <gtest/gtest.h>

#include "hyojo/error.hpp"
#include "hyojo/fit/face_fit.hpp"

using namespace hyojo;

TEST(SurfaceTransfer, BindsToClosestPointAndCarriesValues) {
  // A 3 x 3 grid of unit quads in the z = 0 plane.
  RowMatrixX3f grid(16, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) grid.row(y * 4 + x) << float(x), float(y), 0.f;
  std::vector<int> offsets{0}, indices;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      const int v = y * 4 + x;
      indices.insert(indices.end(), {v, v + 1, v + 5, v + 4});
      offsets.push_back(static_cast<int>(indices.size()));
    }
  RowMatrixX3f targets(3, 3);
  targets << 1.25f, 1.5f, 0.3f,   // above the middle quad
      -1.f, 0.5f, 0.f,            // beyond the left edge: clamps onto it
      2.f, 2.f, -0.1f;            // under a grid vertex
  const SurfaceBinding b = bind_to_surface(grid, offsets, indices, targets);
  EXPECT_NEAR(b.distance[0], 0.3f, 1e-5f);
  EXPECT_NEAR(b.distance[1], 1.0f, 1e-5f);
  EXPECT_NEAR(b.distance[2], 0.1f, 1e-5f);
  // The bound point reproduces the target's projection.
  for (int i = 0; i < 3; ++i) {
    Eigen::RowVector3f p = Eigen::RowVector3f::Zero();
    for (int k = 0; k < 3; ++k) p += b.weights(i, k) * grid.row(b.vertices(i, k));
    EXPECT_NEAR(p.x(), std::max(0.f, targets(i, 0)), 1e-5f) << i;
    EXPECT_NEAR(p.y(), targets(i, 1), 1e-5f) << i;
    EXPECT_NEAR(p.z(), 0.f, 1e-6f) << i;
  }
  // A linear field is carried exactly; falloff scales it.
  RowMatrixX3f field = grid;
  field.col(2) = grid.col(0) * 2.f;
  RowMatrixX3f out(3, 3);
  Eigen::VectorXf falloff(3);
  falloff << 1.f, 1.f, 0.5f;
  apply_binding(b, falloff, field, out);
  EXPECT_NEAR(out(0, 2), 2.5f, 1e-5f);
  EXPECT_NEAR(out(2, 2), 0.5f * 4.f, 1e-5f);
}

TEST(SurfaceTransfer, AKeptIndexBindsAsTheOneOffCall) {
  // A bent strip of triangles: the index, asked twice, answers as bind_to_surface does each time.
  RowMatrixX3f strip(8, 3);
  for (int i = 0; i < 4; ++i) {
    strip.row(2 * i) << float(i), 0.f, 0.2f * float(i * i);
    strip.row(2 * i + 1) << float(i), 1.f, 0.2f * float(i * i);
  }
  std::vector<int> offsets{0}, indices;
  for (int i = 0; i < 3; ++i) {
    indices.insert(indices.end(), {2 * i, 2 * i + 2, 2 * i + 1, 2 * i + 1, 2 * i + 2, 2 * i + 3});
    offsets.push_back(static_cast<int>(indices.size()) - 3);
    offsets.push_back(static_cast<int>(indices.size()));
  }
  const ClosestPointIndex index(strip, offsets, indices);
  for (float lift : {0.3f, -0.7f}) {
    RowMatrixX3f targets(3, 3);
    targets << 0.4f, 0.3f, lift, 1.6f, 0.8f, 0.5f + lift, 2.5f, 0.5f, 1.2f + lift;
    const SurfaceBinding kept = index.bind(targets);
    const SurfaceBinding once = bind_to_surface(strip, offsets, indices, targets);
    EXPECT_EQ(kept.vertices, once.vertices);
    EXPECT_TRUE(kept.weights.isApprox(once.weights));
    EXPECT_TRUE(kept.distance.isApprox(once.distance));
  }
  EXPECT_THROW(ClosestPointIndex(strip, {0}, {}), Error);
}

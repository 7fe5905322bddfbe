// The triangle surface: closest points, border hits, facing triangles, vertex normals, near-vertex hints.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hyojo/error.hpp"
#include "hyojo/mesh/triangle_surface.hpp"

using namespace hyojo;

namespace {

// An n x n grid of unit quads at height z, wound so its normals face +z (or -z when flipped).
Mesh grid(int n, float z = 0.f, bool flipped = false, int first = 0) {
  Mesh m;
  m.vertices.resize((n + 1) * (n + 1), 3);
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.vertices.row(y * (n + 1) + x) << float(x), float(y), z;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int v = first + y * (n + 1) + x;
      if (flipped) m.face_indices.insert(m.face_indices.end(), {v, v + n + 1, v + n + 2, v + 1});
      else m.face_indices.insert(m.face_indices.end(), {v, v + 1, v + n + 2, v + n + 1});
      m.face_offsets.push_back(static_cast<int>(m.face_indices.size()));
    }
  return m;
}

}  // namespace

TEST(TriangleSurface, FansPolygonsAndChecksIndices) {
  const Mesh m = grid(2);
  EXPECT_EQ(triangles_of(m, m.vertex_count(), "grid").size(), 8u);
  EXPECT_THROW(triangles_of(m, 4, "small"), Error);
}

TEST(TriangleSurface, VertexNormalsFollowTheWinding) {
  const Mesh up = grid(3), down = grid(3, 0.f, true);
  const RowMatrixXd Vu = up.vertices.cast<double>(), Vd = down.vertices.cast<double>();
  const RowMatrixXd nu = vertex_normals(Vu, triangles_of(up, up.vertex_count(), "up"));
  const RowMatrixXd nd = vertex_normals(Vd, triangles_of(down, down.vertex_count(), "down"));
  for (Eigen::Index i = 0; i < nu.rows(); ++i) {
    EXPECT_NEAR(nu(i, 2), 1.0, 1e-12) << i;
    EXPECT_NEAR(nd(i, 2), -1.0, 1e-12) << i;
  }
  EXPECT_EQ(plus_z_sign(nu), 1.0);
  EXPECT_EQ(plus_z_sign(nd), -1.0);
}

TEST(TriangleSurface, ClosestPointsAndTheBorder) {
  const Mesh m = grid(4);
  const RowMatrixXd V = m.vertices.cast<double>();
  const TriangleSurface s(V, m, "grid");
  const TriangleSurface::Hit inside = s.closest({1.3, 2.6, 0.5});
  EXPECT_GE(inside.triangle, 0);
  EXPECT_LT((inside.point - Eigen::Vector3d(1.3, 2.6, 0)).norm(), 1e-12);
  EXPECT_NEAR(inside.bary.sum(), 1.0, 1e-12);
  EXPECT_NEAR(inside.normal.z(), 1.0, 1e-12);
  EXPECT_FALSE(inside.border);
  const TriangleSurface::Hit outside = s.closest({-0.7, 2.2, 0.1});  // beyond the x = 0 edge
  EXPECT_LT((outside.point - Eigen::Vector3d(0, 2.2, 0)).norm(), 1e-12);
  EXPECT_TRUE(outside.border);
  // A backward-wound surface still reports normals towards +z.
  const Mesh flipped = grid(4, 0.f, true);
  const RowMatrixXd Vf = flipped.vertices.cast<double>();
  EXPECT_NEAR(TriangleSurface(Vf, flipped, "flipped").closest({1.3, 2.6, 0.5}).normal.z(), 1.0, 1e-12);
}

TEST(TriangleSurface, ClosestFacingSkipsTrianglesThatFaceAway) {
  // Two sheets 1e-3 apart, like closed lips: the lower faces -z, the upper +z.
  Mesh lips = grid(3, 0.f, true);
  const Mesh upper = grid(3, 1e-3f, false, lips.vertex_count());
  const Eigen::Index n = lips.vertices.rows();
  lips.vertices.conservativeResize(2 * n, 3);
  lips.vertices.bottomRows(n) = upper.vertices;
  const int offset = static_cast<int>(lips.face_indices.size());
  lips.face_indices.insert(lips.face_indices.end(), upper.face_indices.begin(), upper.face_indices.end());
  for (size_t f = 1; f < upper.face_offsets.size(); ++f) lips.face_offsets.push_back(offset + upper.face_offsets[f]);
  const RowMatrixXd V = lips.vertices.cast<double>();
  const TriangleSurface s(V, lips, "lips");
  const Eigen::Vector3d q(1.5, 1.5, 0.0004);  // nearer the lower sheet
  const TriangleSurface::Hit down = s.closest_facing(q, {0, 0, -1}, 0.5, 8);
  const TriangleSurface::Hit up = s.closest_facing(q, {0, 0, 1}, 0.5, 8);
  ASSERT_GE(down.triangle, 0);
  ASSERT_GE(up.triangle, 0);
  EXPECT_NEAR(down.point.z(), 0.0, 1e-9);
  EXPECT_NEAR(up.point.z(), 1e-3, 1e-9);
  // No preference: simply the closer sheet.
  EXPECT_NEAR(s.closest_facing(q, Eigen::Vector3d::Zero(), 0.5, 8).point.z(), 0.0, 1e-9);
  // Nothing faces sideways: it falls back to the closest of all.
  EXPECT_NEAR(s.closest_facing(q, {1, 0, 0}, 0.5, 8).point.z(), 0.0, 1e-9);
}

TEST(TriangleSurface, APointCloudIsItsPointsTangentPlanes) {
  Mesh cloud = grid(20);
  cloud.face_offsets = {0};
  cloud.face_indices.clear();
  const RowMatrixXd V = cloud.vertices.cast<double>();
  const TriangleSurface s(V, cloud, "cloud");
  ASSERT_TRUE(s.is_point_cloud());
  const TriangleSurface::Hit in = s.closest({5.3, 5.6, 2.0});
  EXPECT_TRUE(in.has_plane());
  EXPECT_EQ(in.triangle, -1);
  EXPECT_TRUE(in.point.isApprox(Eigen::Vector3d(5.3, 5.6, 0.0), 1e-6)) << in.point.transpose();  // its foot
  EXPECT_NEAR(in.normal.z(), 1.0, 1e-9);  // toward the viewpoint on +z
  EXPECT_FALSE(in.border);
  EXPECT_TRUE(s.closest({26.0, 5.0, 0.5}).border);  // beyond the last column
  // A mesh stays a mesh; two points are too few to fit a plane and stay bare points.
  EXPECT_FALSE(TriangleSurface(V, grid(20), "grid").is_point_cloud());
  Mesh pair;
  pair.vertices = cloud.vertices.topRows(2);
  const RowMatrixXd P = pair.vertices.cast<double>();
  const TriangleSurface bare(P, pair, "pair");
  EXPECT_FALSE(bare.is_point_cloud());
  EXPECT_FALSE(bare.closest({0.2, 0.0, 1.0}).has_plane());
}

TEST(TriangleSurface, ANearVertexOnlySpeedsTheSearch) {
  // A bumpy sheet queried around it, each query with hints near and far (the last answer, a
  // neighbour, the far corner, one out of range): every hit is the one found without a hint,
  // bit for bit, also where vertices tie (the centres of the flat quads are equally near four).
  Mesh m = grid(40);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    if (i % 3 == 0) m.vertices(i, 2) = 0.3f * std::sin(0.7f * m.vertices(i, 0)) * std::cos(0.5f * m.vertices(i, 1));
  const RowMatrixXd V = m.vertices.cast<double>();
  const TriangleSurface s(V, m, "sheet");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 42.0), h(-1.5, 1.5);
  std::vector<Eigen::Vector3d> queries;
  for (int k = 0; k < 2000; ++k) queries.emplace_back(u(rng), u(rng), h(rng));
  for (int x = 0; x < 40; x += 3)
    for (int y = 0; y < 40; y += 7) queries.emplace_back(x + 0.5, y + 0.5, 0.2);  // ties between vertices
  const int last = static_cast<int>(V.rows()) - 1;
  int checked = 0;
  for (const Eigen::Vector3d& q : queries) {
    const TriangleSurface::Hit plain = s.closest(q);
    for (const int hint : {plain.vertex, std::max(0, plain.vertex - 1), std::min(last, plain.vertex + 41), 0, last,
                           last + 10}) {
      const TriangleSurface::Hit warm = s.closest(q, hint);
      ASSERT_EQ(warm.vertex, plain.vertex) << q.transpose() << " hint " << hint;
      ASSERT_EQ(warm.triangle, plain.triangle);
      ASSERT_EQ(warm.point, plain.point);
      ASSERT_EQ(warm.bary, plain.bary);
      ASSERT_EQ(warm.border, plain.border);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6 * static_cast<int>(queries.size()));
}

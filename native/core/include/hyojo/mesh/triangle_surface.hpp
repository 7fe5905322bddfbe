// A triangle surface as a closest-point oracle (k-d tree of its vertices, then the triangles
// around the nearest ones), with the fan triangulation and vertex normals it is built from; a
// point cloud (no faces) is one too, through the tangent planes of its points.
#pragma once
#include <nanoflann.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/point_normals.hpp"
#include "hyojo/types.hpp"

namespace hyojo {

// Fan-triangulates polygons, checking indices against `vertex_count`; `what` names the mesh.
std::vector<Eigen::Vector3i> triangles_of(const Mesh& m, int vertex_count, const std::string& what);

// Area-weighted vertex normals: n_i = sum over triangles abc at i of (b - a) x (c - a), normalised
// (zero for a vertex on no triangle). The winding decides the side; callers orient them.
RowMatrixXd vertex_normals(const Eigen::Ref<const RowMatrixXd>& V, const std::vector<Eigen::Vector3i>& tris);

// -1 when the normals clearly face -z (a backward-wound face), else +1; a closed surface sums to
// about zero and keeps +1.
double plus_z_sign(const RowMatrixXd& normals);

struct CloudAdaptor {
  const std::vector<float>* xyz;
  size_t kdtree_get_point_count() const { return xyz->size() / 3; }
  float kdtree_get_pt(size_t i, size_t d) const { return (*xyz)[3 * i + d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::uint32_t>;

// Closest points on a mesh through its vertices: the candidates for a query are the triangles
// around its nearest vertices, which holds for the fine, even meshes (scans, face templates) it
// is used on. The vertices are held by reference and must outlive the surface.
// Without faces (a point cloud) each point stands for the small plane through it fitted to its
// neighbours (point_normals.hpp), its normal turned toward a viewpoint far out on +z, the side a
// face looks to in registration's work frame (set by the landmarks: pupils on x, up on y); a
// query's closest point is its foot on the nearest point's plane.
class TriangleSurface {
 public:
  TriangleSurface(const Eigen::Ref<const RowMatrixXd>& V, const Mesh& topology, const std::string& what);

  bool has_triangles() const { return !tris_.empty(); }
  int triangle_count() const { return static_cast<int>(tris_.size()); }
  const Eigen::Vector3i& triangle(int f) const { return tris_[f]; }

  struct Hit {
    Eigen::Vector3d point, normal = Eigen::Vector3d::Zero(), bary{1, 0, 0};
    int triangle = -1, vertex = -1;
    bool border = false;  // the point lies on an edge of the mesh's border (or off a cloud's)
    // Whether the hit has a surface normal for point-to-plane terms: a triangle, or a point of a
    // cloud with its fitted plane (a bare vertex has none).
    bool has_plane() const { return triangle >= 0 || !normal.isZero(); }
  };
  // The closest point on the triangles around the nearest vertex (that vertex itself when it is
  // on no triangle). `normal` is the hit triangle's, turned so most of the surface faces +z,
  // which makes normal tests independent of the file's winding. `near_vertex`, a vertex close to q
  // (the last answer for a point that moved a little), only speeds the search: the hit is the same.
  Hit closest(const Eigen::Vector3d& q, int near_vertex = -1) const;
  // The nearest vertex (the first of equally near ones in the tree's order), as closest() finds it.
  std::uint32_t nearest_vertex(const Eigen::Vector3d& q, int near_vertex = -1) const;

  // The closest point on the triangles around the `neighbours` nearest vertices whose own normal
  // (as wound) is within acos(min_cosine) of `facing`, or, when none is (or `facing` is zero), on
  // any of them; the nearest vertex when they lie on no triangle. Sets point, bary, triangle, vertex.
  Hit closest_facing(const Eigen::Vector3d& q, const Eigen::Vector3d& facing, double min_cosine,
                     int neighbours) const;
  static constexpr int kMaxNeighbours = 32;  // more are not looked at
  // Neighbours of a cloud point's plane fit: 12 is the usual choice, enough to average out
  // range noise while the patch stays small against the face's curvature.
  static constexpr int kCloudNeighbours = 12;
  bool is_point_cloud() const { return cloud_ != nullptr; }
  const PointNormals* point_normals() const { return cloud_.get(); }

 private:
  Hit closest_around(const Eigen::Vector3d& q, const std::uint32_t* nearest, size_t found,
                     const Eigen::Vector3d* facing, double min_cosine) const;

  Eigen::Ref<const RowMatrixXd> V_;
  std::vector<float> xyz_;
  CloudAdaptor adaptor_;
  std::vector<Eigen::Vector3i> tris_;
  std::vector<int> start_, incident_;  // vertex -> incident triangles (CSR)
  std::vector<std::array<bool, 3>> border_;
  RowMatrixXd wound_normals_;  // as the triangles are wound
  double orientation_ = 1.0;   // -1 when the surface is clearly wound backwards (faces -z)
  std::unique_ptr<KdTree> tree_;
  std::unique_ptr<PointNormals> cloud_;  // a point cloud's fitted planes; null for a mesh
};

}  // namespace hyojo

// The scan as a closest-point oracle (k-d tree + triangles) and the mesh helpers the registration
// steps share. Private to the registration sources.
#pragma once
#include <nanoflann.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hyojo/mesh.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// Fan-triangulates polygons, checking indices against `vertex_count`.
std::vector<Eigen::Vector3i> triangles_of(const Mesh& m, int vertex_count, const std::string& what);

// Area-weighted vertex normals, oriented so that most of the surface faces +z (out of the face in
// the normalised frame), which makes the test independent of the files' winding.
RowMatrixXd vertex_normals(const Eigen::Ref<const RowMatrixXd>& V, const std::vector<Eigen::Vector3i>& tris);

struct CloudAdaptor {
  const std::vector<float>* xyz;
  size_t kdtree_get_point_count() const { return xyz->size() / 3; }
  float kdtree_get_pt(size_t i, size_t d) const { return (*xyz)[3 * i + d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::uint32_t>;

// The scan as a closest-point oracle: k-d tree on vertices, then the triangles around the nearest.
class ScanSurface {
 public:
  ScanSurface(const Eigen::Ref<const RowMatrixXd>& V, const Mesh& topology, const std::string& what);

  bool has_triangles() const { return !tris_.empty(); }

  struct Hit {
    Eigen::Vector3d point, normal = Eigen::Vector3d::Zero(), bary{1, 0, 0};
    int triangle = -1, vertex = -1;
    bool border = false;
  };
  Hit closest(const Eigen::Vector3d& q) const;

  const Eigen::Vector3i& triangle(int f) const { return tris_[f]; }

 private:
  Eigen::Ref<const RowMatrixXd> V_;
  std::vector<float> xyz_;
  CloudAdaptor adaptor_;
  std::vector<Eigen::Vector3i> tris_;
  std::vector<int> start_, incident_;
  std::vector<std::array<bool, 3>> border_;
  RowMatrixXd normals_;
  std::unique_ptr<KdTree> tree_;
};

}  // namespace hyojo::registration

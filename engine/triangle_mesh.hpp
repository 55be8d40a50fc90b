#pragma once
/// Triangle-mesh walls: STL reading, a uniform grid over the faces, and sphere-mesh contact detection.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/vec.hpp"

namespace ballast::engine {

/// A triangle mesh with welded vertices (shared corners have one index), in metres.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Reads a binary or ASCII STL file, multiplies coordinates by `scale` and welds coincident vertices.
/// Throws SceneError naming the path and the reason (missing file, truncated, no facets, degenerate only).
TriangleMesh read_stl(const std::string& path, double scale = 1.0);

/// Which part of a triangle holds the point closest to a sphere's centre.
enum class MeshFeature : std::uint8_t { Face, Edge, Vertex };

/// One sphere-mesh contact: the closest point on the mesh and the unit normal from it to the centre.
struct MeshContact {
  std::uint32_t triangle = 0;
  MeshFeature feature = MeshFeature::Face;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double distance = 0.0;  ///< centre to `point`, m
};

/// Uniform grid of triangle bounding boxes in the mesh's own coordinates, for candidate look-up.
class MeshIndex {
 public:
  MeshIndex() = default;
  /// Bins every triangle's bounding box into cubic cells of edge `cell_size` (m).
  MeshIndex(const TriangleMesh& mesh, double cell_size);
  /// Appends, ascending and without repeats, the triangles whose bounding box grown by `reach` holds `centre`.
  void candidates(const Vec3& centre, double reach, std::vector<std::uint32_t>& out) const;

 private:
  Vec3 origin_ = Vec3::Zero();
  double cell_size_ = 1.0;
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<std::uint32_t> cell_start_;  ///< CSR offsets, one per cell plus one
  std::vector<std::uint32_t> cell_items_;  ///< triangle ids
  std::vector<std::array<Vec3, 2>> boxes_;  ///< per-triangle bounding box (min, max)
};

/// Closest point on triangle (a, b, c) to p, and which feature holds it; `edge_or_vertex` returns, for an
/// Edge the two corner indices 0..2 it joins, for a Vertex the corner index twice.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, MeshFeature& feature,
                               std::array<int, 2>& edge_or_vertex);

/// Contacts of a sphere (centre, radius) with the candidate triangles, each physical contact counted once:
/// a face contact wins over an edge or vertex contact of a triangle that shares that edge or vertex, an edge
/// contact wins over a vertex contact at its ends, and an edge or vertex reached from several triangles counts
/// once. Appends to `out` in ascending triangle order. `centre` is in the mesh's own coordinates.
void sphere_mesh_contacts(const TriangleMesh& mesh, const Vec3& centre, double radius,
                          const std::vector<std::uint32_t>& candidates, std::vector<MeshContact>& out);

/// Volume, centre of mass and inertia tensor of the solid a closed, outward-facing mesh bounds, at uniform
/// density. `volume` is negative for an inward-facing mesh and meaningless for an open one.
struct MeshMassProperties {
  double volume = 0.0;                            ///< m^3
  Vec3 centre_of_mass = Vec3::Zero();             ///< m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2 about the centre of mass, for `mass`
};
/// The solid's properties for a body of `mass` kg, from signed tetrahedra on the origin (divergence theorem;
/// Tonon, J. Math. Stat. 1 (2004) 8-11, Eqs. 2-3 for the second moments of a tetrahedron).
MeshMassProperties mesh_mass_properties(const TriangleMesh& mesh, double mass);

}  // namespace ballast::engine

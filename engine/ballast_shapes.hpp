#pragma once
/// Angular ballast clump templates: closed triangle meshes (scanned stones, or the built-in crushed-granite
/// polyhedra) filled with overlapping spheres, and the shape measures of the result (Zingg ratios, sieve
/// size).
#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "engine/triangle_mesh.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// How a mesh is filled with spheres (ballast_shapes.cpp describes the method).
struct ShapeFillSettings {
  /// Spheres to place; fewer only if no further sphere would cover a voxel not yet covered.
  int spheres = 20;
  /// Voxels across the longest side of the mesh's bounding box (4..256; memory about 14 bytes a voxel).
  int grid_cells = 40;
  /// Smallest sphere radius, in voxel edges (> 0): a sphere smaller than a voxel covers at most one voxel, so
  /// the grid cannot tell what it adds, and tiny spheres would only shorten a run's time step.
  double min_radius_cells = 1.0;
  /// Smallest sphere radius as a fraction of the largest sphere that fits (0..1; 0: no bound beyond
  /// min_radius_cells). The smallest sphere sets a run's time step (Rayleigh time ~ radius), so 0.5 lets
  /// a clump run at about half a lone sphere's step instead of a fifth, at the cost of the corners.
  double min_radius_ratio = 0.0;
};

/// A mesh filled with spheres, and how well the clump matches it.
struct FilledShape {
  /// The spheres, in the mesh's own frame (m), and the shape's name.
  ClumpTemplate clump;
  /// Volume enclosed by the mesh, exact (divergence theorem), m^3.
  double mesh_volume = 0.0;
  /// Volume of the union of the spheres (union_mass_properties), m^3.
  double clump_volume = 0.0;
  /// 100 (clump_volume - mesh_volume) / mesh_volume; <= 0 up to the union integration's accuracy, since
  /// every sphere lies inside the mesh.
  double volume_error_pct = 0.0;
  /// Extents of the clump along its principal axes of inertia, descending: L >= I >= S, m.
  Vec3 principal_dimensions = Vec3::Zero();
  /// Zingg elongation ratio I / L, in (0, 1].
  double elongation = 1.0;
  /// Zingg flatness ratio S / I, in (0, 1].
  double flatness = 1.0;
  /// The size by which a grading curve sorts this shape: the intermediate principal dimension I (m), since a
  /// stone passes a square-hole sieve whose aperture exceeds its intermediate dimension.
  double sieve_size = 0.0;
  /// Fraction of the voxels inside the mesh that the spheres cover (the grid's estimate of
  /// clump_volume / mesh_volume).
  double coverage = 0.0;
};

/// Fills a closed triangle mesh (in metres; convex or not; every edge traversed as often in each direction,
/// either orientation) with up to `settings.spheres` overlapping spheres that lie inside it: voxelise the
/// interior, take each inside voxel's exact distance to the surface as the radius of a sphere centred there,
/// and pick spheres greedily by the inside volume they newly cover. Deterministic. Throws SceneError for an
/// open or empty mesh, bad settings, or a mesh too thin for the grid (no voxel min_radius_cells deep).
FilledShape fill_with_spheres(const TriangleMesh& closed_mesh, const std::string& name,
                              const ShapeFillSettings& settings = {});

/// Volume enclosed by a closed mesh by the divergence theorem (sum of a . (b x c) / 6 over the triangles),
/// m^3; negative for an inward-facing mesh.
double mesh_volume(const TriangleMesh& mesh);

/// Convex hull of 4..100 points (brute force over triples) as a closed mesh with outward-facing triangles:
/// coplanar points make one face (fanned into triangles), points inside the hull or inside a face or an edge
/// are dropped. Vertices keep their input order. Throws SceneError if the points are all coplanar.
TriangleMesh convex_hull(const std::vector<Vec3>& points);

/// Names of the built-in shapes: "ballast_blocky", "ballast_elongated", "ballast_flaky", "ballast_wedge"
/// (convex polyhedra of crushed granite) and "sphere".
std::vector<std::string> builtin_shape_names();

/// The mesh of a built-in shape, unit size: its intermediate dimension (y extent) is 1, so a clump scale
/// multiplies it to a sieve size. "sphere" gives an icosphere of radius 0.5 (320 triangles, for pictures and
/// walls; its fill is the exact sphere). Throws SceneError listing the known names for an unknown one.
TriangleMesh builtin_shape_mesh(const std::string& name);

/// A built-in shape filled with spheres. With the default settings the four stones' clumps cover 76% to 85%
/// of their volume (volume errors -25% to -15%) and have sieve sizes 0.98 to 1.02 (`ballast shapes` prints
/// them). "sphere" is one sphere of diameter 1 whatever `settings` says, with mesh_volume the exact sphere's
/// pi / 6, so runs can be compared with sphere codes.
FilledShape builtin_shape(const std::string& name, const ShapeFillSettings& settings = {});

}  // namespace ballast::engine

#pragma once
/// Walls turned into triangles for drawing: the floor as a finite quad under the heap, a tube as a ring of
/// quads, a mesh wall as its own triangles.
#include <vector>

#include "engine/scene.hpp"
#include "render/sphere_set.hpp"

namespace ballast::render {

/// Triangles of one wall, three vertices each, with per-vertex normals; drawn opaque or see-through.
struct WallTriangles {
  std::vector<float> positions;  ///< x, y, z per vertex, m
  std::vector<float> normals;    ///< unit, per vertex
  bool translucent = false;      ///< tubes, side planes and meshes: the particles behind must stay visible
};

/// Triangles for every wall. A plane is infinite, so it is drawn as a square centred under `bounds`' centre,
/// 1.5 times the box's diagonal across; a plane facing up (normal z > 0.7) is opaque (the floor), any other
/// see-through. A cylinder is 64 quads around (0.5% wider, so that
/// contact overlaps do not show through); a mesh is its triangles with face normals.
std::vector<WallTriangles> wall_triangles(const std::vector<engine::WallSpec>& walls, const Bounds& bounds);

}  // namespace ballast::render

#include "render/wall_mesh.hpp"

#include <cmath>
#include <variant>

namespace ballast::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTubeSegments = 64;

void add_vertex(WallTriangles& out, const engine::Vec3& p, const engine::Vec3& n) {
  for (int k = 0; k < 3; ++k) {
    out.positions.push_back(static_cast<float>(p[k]));
    out.normals.push_back(static_cast<float>(n[k]));
  }
}

/// Two unit vectors orthogonal to `n` and to each other.
void tangents(const engine::Vec3& n, engine::Vec3& u, engine::Vec3& v) {
  const engine::Vec3 helper = std::abs(n.x()) < 0.9 ? engine::Vec3::UnitX() : engine::Vec3::UnitY();
  u = n.cross(helper).normalized();
  v = n.cross(u);
}

WallTriangles plane_triangles(const engine::PlaneShape& plane, const Bounds& bounds) {
  WallTriangles out;
  const engine::Vec3 n = plane.normal.normalized();
  out.translucent = n.z() <= 0.7;
  // The point of the plane nearest the heap's centre, so the square sits under the heap.
  const engine::Vec3 c = bounds.centre() - n * n.dot(bounds.centre() - plane.point);
  const double half = 0.75 * std::max((bounds.max - bounds.min).norm(), 1e-3);
  engine::Vec3 u, v;
  tangents(n, u, v);
  const engine::Vec3 a = c - half * u - half * v, b = c + half * u - half * v, d = c - half * u + half * v,
                     e = c + half * u + half * v;
  for (const engine::Vec3& p : {a, b, e, a, e, d}) add_vertex(out, p, n);
  return out;
}

WallTriangles tube_triangles(const engine::CylinderShape& tube) {
  WallTriangles out;
  out.translucent = true;
  const engine::Vec3 axis = tube.axis.normalized();
  engine::Vec3 u, v;
  tangents(axis, u, v);
  auto radial = [&](int i) {
    const double phi = 2.0 * kPi * i / kTubeSegments;
    return engine::Vec3(std::cos(phi) * u + std::sin(phi) * v);
  };
  // Drawn 0.5% wider: spheres pressed against the wall overlap it by a fraction of a millimetre, and at the
  // true radius each contact would punch a dark dot through the see-through tube.
  const double radius = 1.005 * tube.radius;
  for (int i = 0; i < kTubeSegments; ++i) {
    const engine::Vec3 r0 = radial(i), r1 = radial(i + 1);
    const engine::Vec3 p0 = tube.base + radius * r0, p1 = tube.base + radius * r1;
    const engine::Vec3 q0 = p0 + tube.height * axis, q1 = p1 + tube.height * axis;
    add_vertex(out, p0, r0), add_vertex(out, p1, r1), add_vertex(out, q1, r1);
    add_vertex(out, p0, r0), add_vertex(out, q1, r1), add_vertex(out, q0, r0);
  }
  return out;
}

WallTriangles mesh_triangles(const engine::TriangleMesh& mesh) {
  WallTriangles out;
  out.translucent = true;
  for (const auto& t : mesh.triangles) {
    const engine::Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const engine::Vec3 cross = (b - a).cross(c - a);
    if (cross.norm() <= 0.0) continue;
    const engine::Vec3 n = cross.normalized();
    add_vertex(out, a, n), add_vertex(out, b, n), add_vertex(out, c, n);
  }
  return out;
}

}  // namespace

std::vector<WallTriangles> wall_triangles(const std::vector<engine::WallSpec>& walls, const Bounds& bounds) {
  std::vector<WallTriangles> out;
  for (const engine::WallSpec& wall : walls) {
    if (const auto* plane = std::get_if<engine::PlaneShape>(&wall.shape)) {
      out.push_back(plane_triangles(*plane, bounds));
    } else if (const auto* tube = std::get_if<engine::CylinderShape>(&wall.shape)) {
      out.push_back(tube_triangles(*tube));
    } else {
      out.push_back(mesh_triangles(std::get<engine::MeshShape>(wall.shape).mesh));
    }
  }
  return out;
}

}  // namespace ballast::render

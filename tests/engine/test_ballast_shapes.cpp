// Ballast shapes: convex hulls, the sphere fill of closed meshes, and the built-in clump templates.
#include <array>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "engine/ballast_shapes.hpp"
#include "engine/errors.hpp"

using namespace ballast::engine;
using Catch::Matchers::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

/// How far a sphere may reach outside the mesh: the fill makes each radius the exact distance to the surface,
/// so only rounding is allowed.
constexpr double kPokeTolerance = 1e-12;

/// The 8 corners of the box [0, a] x [0, b] x [0, c].
std::vector<Vec3> box_corners(double a, double b, double c) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? a : 0.0, i & 2 ? b : 0.0, i & 4 ? c : 0.0);
  return corners;
}

/// Edge use of a mesh: for each undirected edge (low, high), how often it is traversed low -> high and
/// high -> low.
std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> edge_uses(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> uses;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      if (a < b) {
        ++uses[{a, b}].first;
      } else {
        ++uses[{b, a}].second;
      }
    }
  }
  return uses;
}

/// Closed and consistently oriented: every edge is shared by exactly two triangles, once in each direction.
bool closed_two_manifold(const TriangleMesh& mesh) {
  for (const auto& [edge, use] : edge_uses(mesh)) {
    if (use.first != 1 || use.second != 1) return false;
  }
  return true;
}

/// Largest distance by which a sphere reaches outside a convex mesh: over spheres and face planes,
/// n . c + r - n . a for the outward unit normal n of a face through corner a.
double worst_poke_convex(const TriangleMesh& mesh, const std::vector<TemplateSphere>& spheres) {
  double worst = -1e300;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    for (const TemplateSphere& s : spheres) worst = std::max(worst, n.dot(s.centre - a) + s.radius);
  }
  return worst;
}

/// An L-shaped prism of height h: the square [0, 2]^2 without its quarter [1, 2]^2, extruded along z
/// (non-convex; volume 3 h). Its outline is star-shaped from the reflex corner (1, 1), so both caps are fans
/// from it.
TriangleMesh l_prism(double h) {
  const std::array<std::array<double, 2>, 6> outline = {
      {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}, {0.0, 2.0}}};  // counter-clockwise
  TriangleMesh mesh;
  for (const double z : {0.0, h}) {
    for (const auto& p : outline) mesh.vertices.emplace_back(p[0], p[1], z);
  }
  const std::uint32_t reflex = 3;
  for (std::uint32_t k = 0; k < 6; ++k) {
    const std::uint32_t next = (k + 1) % 6;
    // Walls: outward for a counter-clockwise outline.
    mesh.triangles.push_back({k, next, next + 6});
    mesh.triangles.push_back({k, next + 6, k + 6});
    // Caps: the fan from the reflex corner, bottom facing down and top facing up.
    if (k != reflex && next != reflex) {
      mesh.triangles.push_back({reflex, next, k});
      mesh.triangles.push_back({reflex + 6, k + 6, next + 6});
    }
  }
  return mesh;
}

}  // namespace

TEST_CASE("the hull of a unit cube encloses volume 1", "[shapes]") {
  // Expected: V = a^3 = 1 for a = 1 (divergence theorem, exact up to rounding); 8 corners, 6 square faces as
  // 12 triangles. Points on a face, on an edge and inside add nothing to a convex hull.
  std::vector<Vec3> points = box_corners(1.0, 1.0, 1.0);
  points.emplace_back(0.5, 0.5, 1.0);  // face centre
  points.emplace_back(1.0, 0.5, 0.0);  // edge midpoint
  points.emplace_back(0.3, 0.6, 0.2);  // inside
  const TriangleMesh cube = convex_hull(points);
  CHECK(cube.vertices.size() == 8);
  CHECK(cube.triangles.size() == 12);
  CHECK(closed_two_manifold(cube));
  CHECK(mesh_volume(cube) == Approx(1.0).epsilon(1e-14));

  CHECK_THROWS_AS(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), SceneError);  // all coplanar
  CHECK_THROWS_AS(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), SceneError);             // too few
}

TEST_CASE("a cube and a box filled with 20 to 30 spheres stay inside and lose at most 25% of volume",
          "[shapes]") {
  // Expected: every sphere lies inside the box (its radius is the exact distance of its centre to the
  // surface), so the clump volume is below the box's: volume error in [-25%, 0%] (0.5% allowed above for
  // the union integration's accuracy). Measured with 40 cells: cube 20 spheres -20.5%, box 1 x 0.75 x 0.5
  // 20 spheres -23.3%, 30 spheres -19.0%. The voxel coverage agrees with clump / mesh volume within 0.03
  // (it counts voxel centres: cube 0.800 vs 0.795, box 0.783 vs 0.767).
  struct Case {
    Vec3 size;
    int spheres;
  };
  for (const Case& c : {Case{{1.0, 1.0, 1.0}, 20}, Case{{1.0, 0.75, 0.5}, 20}, Case{{1.0, 0.75, 0.5}, 30}}) {
    const TriangleMesh box = convex_hull(box_corners(c.size.x(), c.size.y(), c.size.z()));
    ShapeFillSettings settings;
    settings.spheres = c.spheres;
    const FilledShape filled = fill_with_spheres(box, "box", settings);
    CAPTURE(c.size.transpose(), c.spheres, filled.volume_error_pct, filled.coverage);
    CHECK(filled.clump.spheres.size() == static_cast<std::size_t>(c.spheres));
    CHECK(filled.clump.name == "box");
    CHECK(filled.mesh_volume == Approx(c.size.prod()).epsilon(1e-14));
    CHECK(filled.volume_error_pct >= -25.0);
    CHECK(filled.volume_error_pct <= 0.5);
    CHECK(std::abs(filled.coverage - filled.clump_volume / filled.mesh_volume) < 0.03);
    for (const TemplateSphere& s : filled.clump.spheres) {
      CHECK(s.radius > 0.0);
      for (int a = 0; a < 3; ++a) {
        CHECK(s.centre[a] - s.radius >= -kPokeTolerance);
        CHECK(s.centre[a] + s.radius <= c.size[a] + kPokeTolerance);
      }
    }
  }
}

TEST_CASE("the fill of a cube on a 40^3 grid takes well under a second", "[shapes]") {
  // Expected: about 0.05 s measured (64000 inside voxels, Release); 1 s is the stated requirement.
  const TriangleMesh cube = convex_hull(box_corners(1.0, 1.0, 1.0));
  const auto start = std::chrono::steady_clock::now();
  const FilledShape filled = fill_with_spheres(cube, "cube", {});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(filled.clump.spheres.size() == 20);
  CHECK(seconds < 1.0);
}

TEST_CASE("every built-in stone is a closed hull, filled within its bounds, with sieve size 1", "[shapes]") {
  // Expected, from the vertex lists in engine/ballast_shapes.cpp: every listed corner is a hull corner
  // (15, 15, 14, 12 of them); each hull is a closed two-manifold of genus 0, so V - E + F = 2 (Euler); the
  // y extent is 1. With the default 20 spheres the measured volume errors are -14.7% (blocky), -21.2%
  // (elongated), -24.6% (flaky), -22.6% (wedge): bound [-30%, 0%], 0.5% allowed above for the union
  // integration. Measured sieve sizes (the clump's intermediate principal dimension) 0.991, 0.980, 0.980,
  // 1.017: bound 1 within 5%. The Zingg ratios lie in (0, 1] by the ordering L >= I >= S.
  const std::map<std::string, std::size_t> corners = {
      {"ballast_blocky", 15}, {"ballast_elongated", 15}, {"ballast_flaky", 14}, {"ballast_wedge", 12}};
  const std::vector<std::string> names = builtin_shape_names();
  REQUIRE(names.size() == corners.size() + 1);
  for (const std::string& name : names) {
    CAPTURE(name);
    const TriangleMesh mesh = builtin_shape_mesh(name);
    const std::size_t v = mesh.vertices.size(), e = edge_uses(mesh).size(), f = mesh.triangles.size();
    CHECK(closed_two_manifold(mesh));
    CHECK(static_cast<long>(v) - static_cast<long>(e) + static_cast<long>(f) == 2);
    CHECK(mesh_volume(mesh) > 0.0);  // outward-facing
    if (name == "sphere") continue;  // its own test below

    CHECK(v == corners.at(name));
    double y_lo = 1e300, y_hi = -1e300;
    for (const Vec3& p : mesh.vertices) {
      y_lo = std::min(y_lo, p.y());
      y_hi = std::max(y_hi, p.y());
    }
    CHECK(y_hi - y_lo == Approx(1.0).epsilon(1e-12));

    const FilledShape filled = builtin_shape(name);
    CAPTURE(filled.volume_error_pct, filled.sieve_size, filled.elongation, filled.flatness);
    CHECK(filled.clump.name == name);
    CHECK(filled.clump.spheres.size() == 20);
    CHECK(filled.mesh_volume == Approx(mesh_volume(mesh)).epsilon(1e-14));
    CHECK(filled.volume_error_pct >= -30.0);
    CHECK(filled.volume_error_pct <= 0.5);
    CHECK(filled.elongation > 0.0);
    CHECK(filled.elongation <= 1.0);
    CHECK(filled.flatness > 0.0);
    CHECK(filled.flatness <= 1.0);
    CHECK(filled.sieve_size == filled.principal_dimensions[1]);
    CHECK(filled.sieve_size == Approx(1.0).epsilon(0.05));
    CHECK(worst_poke_convex(mesh, filled.clump.spheres) <= kPokeTolerance);
  }
}

TEST_CASE("more spheres give a smaller volume error", "[shapes]") {
  // Expected: the greedy fill with k spheres is the first k spheres of any longer fill, so the covered
  // volume only grows and |error| only shrinks. Measured on ballast_blocky: 5, 10, 20, 30, 40 spheres give
  // -30.2%, -20.8%, -14.7%, -11.6%, -9.7%.
  const TriangleMesh mesh = builtin_shape_mesh("ballast_blocky");
  ShapeFillSettings settings;
  settings.spheres = 40;
  const FilledShape longest = fill_with_spheres(mesh, "blocky", settings);
  double previous = 1e300;
  for (const int k : {5, 10, 20, 30, 40}) {
    settings.spheres = k;
    const FilledShape filled = fill_with_spheres(mesh, "blocky", settings);
    CAPTURE(k, filled.volume_error_pct);
    CHECK(std::abs(filled.volume_error_pct) < previous);
    previous = std::abs(filled.volume_error_pct);
    for (int i = 0; i < k; ++i) {
      CHECK(filled.clump.spheres[i].centre == longest.clump.spheres[i].centre);
      CHECK(filled.clump.spheres[i].radius == longest.clump.spheres[i].radius);
    }
  }
  CHECK(previous < 12.0);
}

TEST_CASE("a minimum radius ratio bounds the smallest sphere, which sets the time step", "[shapes]") {
  // Expected: no sphere under min_radius_ratio x the largest; every sphere still inside the stone. Measured
  // on ballast_blocky with 10 spheres: ratio 0 gives a smallest sphere of 0.204 sieve sizes and -20.8%
  // volume, ratio 0.7 gives 0.298 and -21.0% (the repose test's default fill).
  const TriangleMesh mesh = builtin_shape_mesh("ballast_blocky");
  ShapeFillSettings free_fill{10}, bounded{10};
  bounded.min_radius_ratio = 0.7;
  const FilledShape a = fill_with_spheres(mesh, "blocky", free_fill), b = fill_with_spheres(mesh, "blocky", bounded);
  auto smallest = [](const FilledShape& f) {
    double r = 1e300;
    for (const TemplateSphere& s : f.clump.spheres) r = std::min(r, s.radius);
    return r;
  };
  double largest = 0.0;
  for (const TemplateSphere& s : b.clump.spheres) largest = std::max(largest, s.radius);
  CHECK(smallest(b) >= 0.7 * largest * (1.0 - 1e-12));
  CHECK(smallest(b) / b.sieve_size > 1.4 * smallest(a) / a.sieve_size);
  CHECK(b.volume_error_pct == Approx(a.volume_error_pct).margin(1.0));
  CHECK(b.volume_error_pct <= 0.5);
  bounded.min_radius_ratio = 1.5;
  CHECK_THROWS_WITH(fill_with_spheres(mesh, "blocky", bounded), Catch::Contains("min_radius_ratio"));
}

TEST_CASE("the fill is deterministic and does not depend on the mesh's orientation", "[shapes]") {
  // Expected: bit-identical spheres from the same input (no random numbers, ties broken by voxel index); an
  // inward-facing copy of the mesh (every triangle reversed) encloses the same solid and gives the same
  // spheres, with the volume reported positive.
  const TriangleMesh mesh = builtin_shape_mesh("ballast_wedge");
  TriangleMesh inverted = mesh;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  CHECK(mesh_volume(inverted) == Approx(-mesh_volume(mesh)));
  const FilledShape a = fill_with_spheres(mesh, "wedge", {});
  const FilledShape b = fill_with_spheres(mesh, "wedge", {});
  const FilledShape c = fill_with_spheres(inverted, "wedge", {});
  REQUIRE(a.clump.spheres.size() == b.clump.spheres.size());
  REQUIRE(a.clump.spheres.size() == c.clump.spheres.size());
  for (std::size_t i = 0; i < a.clump.spheres.size(); ++i) {
    CHECK(a.clump.spheres[i].centre == b.clump.spheres[i].centre);
    CHECK(a.clump.spheres[i].radius == b.clump.spheres[i].radius);
    CHECK(a.clump.spheres[i].centre == c.clump.spheres[i].centre);
    CHECK(a.clump.spheres[i].radius == c.clump.spheres[i].radius);
  }
  CHECK(a.clump_volume == b.clump_volume);
  CHECK(c.mesh_volume == Approx(a.mesh_volume));
}

TEST_CASE("a built-in stone's fill, kept after the first, is the fill made afresh", "[shapes]") {
  // builtin_shape keeps each stone's fill by its settings; what it gives again must be what a fresh fill of
  // the same mesh gives, and other settings must not get the kept one.
  const ShapeFillSettings ten{10, 40, 1.0, 0.7};
  const FilledShape first = builtin_shape("ballast_blocky", ten), again = builtin_shape("ballast_blocky", ten);
  const FilledShape fresh = fill_with_spheres(builtin_shape_mesh("ballast_blocky"), "ballast_blocky", ten);
  REQUIRE(again.clump.spheres.size() == fresh.clump.spheres.size());
  for (std::size_t i = 0; i < fresh.clump.spheres.size(); ++i) {
    CHECK(first.clump.spheres[i].centre == fresh.clump.spheres[i].centre);
    CHECK(again.clump.spheres[i].centre == fresh.clump.spheres[i].centre);
    CHECK(again.clump.spheres[i].radius == fresh.clump.spheres[i].radius);
  }
  CHECK(again.clump_volume == fresh.clump_volume);
  CHECK(again.clump.name == "ballast_blocky");
  const FilledShape twenty = builtin_shape("ballast_blocky", {20, 40, 1.0, 0.7});
  CHECK(twenty.clump.spheres.size() > again.clump.spheres.size());
  CHECK(builtin_shape("ballast_flaky", ten).clump.name == "ballast_flaky");
}

TEST_CASE("a non-convex mesh is filled without spheres entering its notch", "[shapes]") {
  // Expected: an L-shaped prism (volume 3 h, h = 1: two arms of 1 x 1 section) is filled like any other
  // mesh: no sphere crosses the outer box [0, 2]^2 x [0, h] nor reaches into the missing quarter [1, 2]^2
  // (distance from its centre to that square in x-y at least its radius). Measured: volume error -26.3%
  // with 20 spheres (the same method on a 0.6-high prism, thinner arms: -33.5%), bound [-35%, 0%].
  const double h = 1.0;
  const TriangleMesh mesh = l_prism(h);
  REQUIRE(closed_two_manifold(mesh));
  const FilledShape filled = fill_with_spheres(mesh, "ell", {});
  CAPTURE(filled.volume_error_pct);
  CHECK(filled.mesh_volume == Approx(3.0 * h).epsilon(1e-14));
  CHECK(filled.volume_error_pct >= -35.0);
  CHECK(filled.volume_error_pct <= 0.5);
  for (const TemplateSphere& s : filled.clump.spheres) {
    const Vec3& c = s.centre;
    CHECK(c.x() - s.radius >= -kPokeTolerance);
    CHECK(c.y() - s.radius >= -kPokeTolerance);
    CHECK(c.z() - s.radius >= -kPokeTolerance);
    CHECK(c.x() + s.radius <= 2.0 + kPokeTolerance);
    CHECK(c.y() + s.radius <= 2.0 + kPokeTolerance);
    CHECK(c.z() + s.radius <= h + kPokeTolerance);
    const double dx = std::max(1.0 - c.x(), 0.0), dy = std::max(1.0 - c.y(), 0.0);
    CHECK(std::hypot(dx, dy) >= s.radius - kPokeTolerance);
  }
}

TEST_CASE("open meshes, bad settings and unknown shape names are refused", "[shapes]") {
  // Expected: SceneError; an unknown name's message lists every known name.
  TriangleMesh open = builtin_shape_mesh("ballast_blocky");
  open.triangles.pop_back();
  CHECK_THROWS_WITH(fill_with_spheres(open, "open", {}), Contains("not closed"));
  ShapeFillSettings none;
  none.spheres = 0;
  CHECK_THROWS_AS(builtin_shape("ballast_blocky", none), SceneError);
  ShapeFillSettings coarse;
  coarse.grid_cells = 2;
  CHECK_THROWS_AS(builtin_shape("ballast_blocky", coarse), SceneError);

  CHECK_THROWS_AS(builtin_shape_mesh("granite"), SceneError);
  CHECK_THROWS_AS(builtin_shape("granite"), SceneError);
  for (const std::string& known : builtin_shape_names()) {
    CHECK_THROWS_WITH(builtin_shape("granite"), Contains(known) && Contains("granite"));
  }
}

TEST_CASE("the sphere shape is one sphere of diameter 1", "[shapes]") {
  // Expected: radius 0.5 at the origin; volume pi / 6 both as the mesh (the exact sphere) and as the clump
  // (union_mass_properties is exact for one sphere), so the volume error is 0; L = I = S = 1, sieve size 1.
  // Its picture mesh is an icosphere of radius 0.5: 162 vertices, 320 triangles.
  ShapeFillSettings many;
  many.spheres = 30;  // ignored: the sphere is one sphere
  const FilledShape sphere = builtin_shape("sphere", many);
  REQUIRE(sphere.clump.spheres.size() == 1);
  CHECK(sphere.clump.spheres[0].radius == 0.5);
  CHECK(sphere.clump.spheres[0].centre == Vec3::Zero());
  CHECK(sphere.mesh_volume == Approx(kPi / 6.0).epsilon(1e-15));
  CHECK(sphere.clump_volume == Approx(kPi / 6.0).epsilon(1e-12));
  CHECK(std::abs(sphere.volume_error_pct) < 1e-9);
  CHECK(sphere.sieve_size == Approx(1.0).epsilon(1e-12));
  CHECK(sphere.elongation == Approx(1.0).epsilon(1e-12));
  CHECK(sphere.flatness == Approx(1.0).epsilon(1e-12));

  const TriangleMesh picture = builtin_shape_mesh("sphere");
  CHECK(picture.vertices.size() == 162);
  CHECK(picture.triangles.size() == 320);
  for (const Vec3& p : picture.vertices) CHECK(p.norm() == Approx(0.5).epsilon(1e-14));
}

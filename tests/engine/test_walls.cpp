// Walls: the loads they report, the cylinder's geometry, and mesh walls that behave like planes.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/simulation.hpp"
#include "engine/walls.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {

// A square floor z = 0 of half-width `half` made of two triangles whose shared edge is the diagonal
// from (-half, -half) to (half, half).
engine::WallSpec two_triangle_floor(double half) {
  engine::TriangleMesh mesh;
  mesh.vertices = {Vec3(-half, -half, 0), Vec3(half, -half, 0), Vec3(half, half, 0), Vec3(-half, half, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  engine::WallSpec w;
  w.shape = engine::MeshShape{mesh, "two triangles"};
  return w;
}

double sphere_mass(double radius) { return 2600.0 * 4.0 / 3.0 * M_PI * std::pow(radius, 3); }

}  // namespace

TEST_CASE("a sphere resting on the floor loads it with its weight", "[walls]") {
  // Statics: the floor carries m g; about a torque point 1 m along x the weight at x = 0 gives a moment
  // r x F = (-1, 0, 0) x (0, 0, -m g) = (0, -m g, 0).
  for (bool mesh : {false, true}) {
    engine::Scene s = test::one_material_scene(0.3, 0.5, 0.0);
    s.gravity = Vec3(0, 0, -9.81);
    // Resting exactly on the mesh's shared diagonal edge: one contact, not two.
    s.walls = {mesh ? two_triangle_floor(0.1) : test::floor_plane()};
    s.walls[0].torque_point = Vec3(1, 0, 0);
    s.particles = {test::sphere(Vec3(0, 0, 0.01), 0.01)};
    engine::Simulation sim(s);
    sim.advance_to(0.05);
    const double weight = sphere_mass(0.01) * 9.81;
    INFO((mesh ? "mesh" : "plane") << " floor");
    CHECK(sim.wall_loads()[0].force.z() == Approx(-weight).epsilon(1e-3));
    CHECK(sim.wall_loads()[0].torque.y() == Approx(-weight).epsilon(1e-3));
    CHECK(sim.contact_count() == 1);
  }
}

TEST_CASE("a sphere bouncing on a mesh floor's shared edge rebounds as on a plane", "[walls][mesh]") {
  // Expected: the set restitution within 2%, as for the plane; a double-counted edge would double the
  // stiffness and the damping and change both e and the contact time.
  const double e = 0.5;
  engine::Scene s = test::one_material_scene(e, 0.5, 0.0);
  s.time.rayleigh_fraction = 0.05;
  s.walls = {two_triangle_floor(0.1)};
  s.particles = {test::sphere(Vec3(0.02, 0.02, 0.0101), 0.01, Vec3(0, 0, -1.0))};
  engine::Simulation sim(s);
  bool touched = false;
  while (sim.time() < 0.01) {
    sim.step();
    if (sim.particles().position[0].z() < 0.01) touched = true;
    else if (touched) break;
  }
  CHECK(sim.particles().velocity[0].z() == Approx(e).epsilon(0.02));
  CHECK(std::abs(sim.particles().velocity[0].x()) < 1e-9);
}

TEST_CASE("the cylinder wall is touched from inside, outside and at its rims", "[walls]") {
  const engine::CylinderShape c{Vec3::Zero(), Vec3::UnitZ(), 0.125, 0.9};
  // Inside, 5 mm from the mantle: the normal points to the axis.
  auto inside = engine::closest_point(c, Vec3::Zero(), Vec3(0.12, 0, 0.4));
  CHECK(inside.distance == Approx(0.005));
  CHECK(inside.normal.x() == Approx(-1.0));
  // Outside: the normal points away from the axis.
  auto outside = engine::closest_point(c, Vec3::Zero(), Vec3(0, 0.13, 0.4));
  CHECK(outside.distance == Approx(0.005));
  CHECK(outside.normal.y() == Approx(1.0));
  // Below the bottom rim of a cylinder lifted by 0.05 m: the nearest point is on the rim circle.
  auto rim = engine::closest_point(c, Vec3(0, 0, 0.05), Vec3(0.125, 0, 0.04));
  CHECK(rim.point.z() == Approx(0.05));
  CHECK(rim.distance == Approx(0.01));
  CHECK(rim.normal.z() == Approx(-1.0));
}

TEST_CASE("a rising frictionless cylinder leaves a resting sphere where it was", "[walls]") {
  // The cylinder has no friction (as in the paper's repose test) and moves only along its axis, so it
  // exerts no vertical force on a sphere inside it that it does not press against.
  engine::Scene s = test::one_material_scene(0.5, 0.0, 0.0, engine::RollingModel::None);
  s.materials.push_back({"pvc", 1400.0, 3.0e9, 0.38});
  s.interactions.push_back({0, 1, 0.5, 0.0, 0.0, engine::RollingModel::None, {}, 0.3});
  s.gravity = Vec3(0, 0, -9.81);
  engine::WallSpec tube;
  tube.material = 1;
  tube.velocity = Vec3(0, 0, 0.01);
  tube.shape = engine::CylinderShape{Vec3::Zero(), Vec3::UnitZ(), 0.03, 0.2};
  s.walls = {test::floor_plane(), tube};
  s.particles = {test::sphere(Vec3(0.0205, 0, 0.01), 0.01)};  // pressed 0.5 mm into the tube
  engine::Simulation sim(s);
  sim.step();
  CHECK(sim.wall_loads()[1].force.x() > 0);  // the sphere pushes the tube outward...
  CHECK(std::abs(sim.wall_loads()[1].force.z()) < 1e-12);  // ...and a frictionless tube cannot lift it
  sim.advance_to(0.05);
  CHECK(sim.particles().position[0].z() == Approx(0.01).margin(1e-4));
  CHECK(sim.wall_displacement(1).z() == Approx(0.01 * sim.time()).epsilon(1e-12));
}

// Walls that are rigid bodies (WallSpec::body) and particles held in place (ParticleSpec::fixed), checked
// against statics and Coulomb's law, which hold whatever the contact model: a box at rest on supports
// loads them with its weight m g (and they push back with the same force: Newton's third law), it does not
// slide under a push below mu m g and slides with a = (F - mu m g) / m above it, and a box dropped on a
// bed comes to rest with its weight carried down to the floor.
#include <catch2/catch.hpp>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {

constexpr double kGravity = 9.81;
constexpr double kBoxMass = 0.5;         // kg
constexpr double kFriction = 0.5;        // mu of every pair, box-sphere included
constexpr double kRadius = 0.01;         // m, the supports
constexpr double kSpacing = 0.021;       // m: the supports do not touch one another
constexpr double kBoxHalf[3] = {0.03, 0.03, 0.01};  // m

// A closed box mesh about the origin, outward-facing triangles.
engine::TriangleMesh box_mesh() {
  engine::TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back({(i & 1 ? 1 : -1) * kBoxHalf[0], (i & 2 ? 1 : -1) * kBoxHalf[1], (i & 4 ? 1 : -1) * kBoxHalf[2]});
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Ballast spheres at E = 5.45e8 Pa (the repose test's), restitution 0.3 so that a box settles in a fraction
// of a second, friction kFriction, no rolling friction; gravity along -z.
engine::Scene scene_with_box(const std::array<bool, 3>& free_axes, double box_bottom) {
  engine::Scene s = test::one_material_scene(0.3, kFriction, 0.0);
  s.materials[0].youngs_modulus = 5.45e8;
  s.gravity = {0.0, 0.0, -kGravity};
  engine::WallSpec box;
  box.shape = engine::MeshShape{box_mesh(), "box"};
  box.body = engine::WallBody{kBoxMass, free_axes, Vec3::Zero()};
  // The mesh is placed by moving its vertices: the box's bottom face at z = box_bottom.
  auto& mesh = std::get<engine::MeshShape>(box.shape).mesh;
  for (Vec3& v : mesh.vertices) v.z() += box_bottom + kBoxHalf[2];
  s.walls.push_back(box);
  s.time.duration = 0.5;
  return s;
}

// Nine supports in a 3 x 3 square, tops at z = 2 kRadius.
void add_supports(engine::Scene& s, bool fixed) {
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      engine::ParticleSpec p = test::sphere({i * kSpacing, j * kSpacing, kRadius}, kRadius);
      p.fixed = fixed;
      s.particles.push_back(p);
    }
  }
}

// The sum of the contact forces on the particles: each body's force less its weight.
Vec3 contact_force_on_particles(const engine::Simulation& sim, const Vec3& gravity) {
  Vec3 total = Vec3::Zero();
  const engine::ParticleArrays& b = sim.particles();
  for (std::size_t i = 0; i < b.size(); ++i) total += b.force[i] - b.mass[i] * gravity;
  return total;
}

}  // namespace

TEST_CASE("a box at rest on fixed supports loads them with its weight, and they hold still", "[engine][rigid-wall]") {
  engine::Scene s = scene_with_box({false, false, true}, 2.0 * kRadius + 0.0005);
  add_supports(s, true);
  engine::Simulation sim(s);
  const engine::ParticleArrays start = sim.particles();
  sim.advance_to(0.5);
  const double weight = kBoxMass * kGravity;
  CHECK(std::abs(sim.wall_velocity(0).z()) < 1e-4);
  // At rest: the particles push the box up with its weight (to 0.1%: what is left of the settling).
  CHECK(sim.wall_loads()[0].force.z() == Approx(weight).epsilon(1e-3));
  // Newton's third law, to rounding: the supports receive what the box receives, with the opposite sign.
  const Vec3 on_supports = contact_force_on_particles(sim, s.gravity);
  CHECK((on_supports + sim.wall_loads()[0].force).norm() < 1e-9 * weight);
  // Fixed supports have not moved by a bit.
  const engine::ParticleArrays& now = sim.particles();
  for (std::size_t i = 0; i < now.size(); ++i) {
    CHECK(now.position[i] == start.position[i]);
    CHECK(now.velocity[i] == Vec3::Zero());
  }
  // The box came down by the supports' overlap only: about a micrometre at this load, far below 0.5 mm.
  CHECK(sim.wall_displacement(0).z() == Approx(-0.0005).margin(2e-5));
  CHECK(sim.wall_displacement(0).x() == 0.0);  // prescribed axes keep their velocity (zero)
}

TEST_CASE("a box on fixed supports stays under a push below mu m g and slides at (F - mu m g) / m above it",
          "[engine][rigid-wall]") {
  engine::Scene s = scene_with_box({true, false, true}, 2.0 * kRadius + 0.0005);
  add_supports(s, true);
  engine::Simulation sim(s);
  sim.advance_to(0.4);  // settled, as in the case above
  const double coulomb = kFriction * kBoxMass * kGravity;

  sim.set_wall_load(0, {0.9 * coulomb, 0.0, 0.0});
  const double x_before = sim.wall_displacement(0).x();
  sim.advance_to(0.6);
  // The tangential springs stretch by micrometres, and the box stops there.
  CHECK(std::abs(sim.wall_displacement(0).x() - x_before) < 2e-5);
  CHECK(std::abs(sim.wall_velocity(0).x()) < 1e-3);

  sim.set_wall_load(0, {1.1 * coulomb, 0.0, 0.0});
  sim.advance_to(0.65);  // the springs reach the Coulomb limit and the slide begins
  const double t0 = sim.time(), v0 = sim.wall_velocity(0).x();
  sim.advance_to(0.75);
  const double acceleration = (sim.wall_velocity(0).x() - v0) / (sim.time() - t0);
  // Coulomb: a = (1.1 - 1) mu g = 0.4905 m/s^2, whatever the springs and dampers (the box cannot tilt).
  CHECK(acceleration == Approx(0.1 * kFriction * kGravity).epsilon(0.02));
  CHECK(sim.wall_displacement(0).x() > 1e-3);
}

TEST_CASE("a box dropped on a bed of free spheres comes to rest with its weight carried to the floor",
          "[engine][rigid-wall]") {
  engine::Scene s = scene_with_box({false, false, true}, 2.0 * kRadius + 0.01);  // 1 cm above the bed
  add_supports(s, false);
  s.walls.push_back(test::floor_plane());
  engine::Simulation sim(s);
  sim.advance_to(0.6);
  const double box_weight = kBoxMass * kGravity;
  double bed_weight = 0.0;
  for (double m : sim.particles().mass) bed_weight += m * kGravity;
  CHECK(std::abs(sim.wall_velocity(0).z()) < 1e-4);
  CHECK(sim.wall_displacement(0).z() < -0.0099);  // it fell the 1 cm gap
  CHECK(sim.wall_loads()[0].force.z() == Approx(box_weight).epsilon(2e-3));
  CHECK(-sim.wall_loads()[1].force.z() == Approx(box_weight + bed_weight).epsilon(2e-3));
}

TEST_CASE("a run with a free, turning wall resumes from a saved state to the same bits", "[engine][rigid-wall]") {
  engine::Scene s = scene_with_box({true, false, true}, 2.0 * kRadius + 0.005);
  add_supports(s, true);
  s.walls[0].body->load = {0.3, 0.0, 0.0};
  s.walls[0].body->free_rotation = true;
  s.walls[0].body->angular_velocity = {0.2, 0.1, 0.0};
  engine::Simulation straight(s);
  straight.advance_steps(3000);
  std::stringstream saved;
  straight.save_state(saved);
  straight.advance_steps(3000);
  engine::Simulation resumed(s);
  const std::string bytes = saved.str();
  std::istringstream in(bytes);
  resumed.load_state(in, bytes.size());
  resumed.advance_steps(3000);
  CHECK(resumed.wall_displacement(0) == straight.wall_displacement(0));
  CHECK(resumed.wall_velocity(0) == straight.wall_velocity(0));
  CHECK(resumed.wall_loads()[0].force == straight.wall_loads()[0].force);
  CHECK(resumed.wall_turn(0).coeffs() == straight.wall_turn(0).coeffs());
  CHECK(resumed.wall_angular_velocity(0) == straight.wall_angular_velocity(0));
}

TEST_CASE("a closed mesh's solid has the volume, centre of mass and inertia of the box it bounds",
          "[engine][rigid-wall]") {
  engine::TriangleMesh box = box_mesh();
  const Vec3 shift(0.3, -0.2, 0.1);
  for (Vec3& v : box.vertices) v += shift;
  const engine::MeshMassProperties mp = engine::mesh_mass_properties(box, kBoxMass);
  const double a = 2 * kBoxHalf[0], b = 2 * kBoxHalf[1], c = 2 * kBoxHalf[2];
  CHECK(mp.volume == Approx(a * b * c).epsilon(1e-12));
  CHECK((mp.centre_of_mass - shift).norm() < 1e-14);
  // A solid cuboid: I_xx = m (b^2 + c^2) / 12 and the like, no products of inertia.
  CHECK(mp.inertia(0, 0) == Approx(kBoxMass * (b * b + c * c) / 12).epsilon(1e-10));
  CHECK(mp.inertia(1, 1) == Approx(kBoxMass * (a * a + c * c) / 12).epsilon(1e-10));
  CHECK(mp.inertia(2, 2) == Approx(kBoxMass * (a * a + b * b) / 12).epsilon(1e-10));
  CHECK(std::abs(mp.inertia(0, 1)) + std::abs(mp.inertia(0, 2)) + std::abs(mp.inertia(1, 2)) < 1e-15);
  for (auto& t : box.triangles) std::swap(t[1], t[2]);  // inward-facing
  CHECK(engine::mesh_mass_properties(box, kBoxMass).volume < 0.0);
}

TEST_CASE("a turning wall in free flight keeps its angular momentum and spins at its rate", "[engine][rigid-wall]") {
  engine::Scene s = scene_with_box({false, false, false}, 0.5);
  s.gravity = Vec3::Zero();
  s.particles.push_back(test::sphere({0.5, 0.5, -0.5}, kRadius));  // far away: sets the time step
  s.walls[0].body->free_rotation = true;
  SECTION("about a principal axis: the angle is omega t") {
    s.walls[0].body->angular_velocity = {0.0, 0.0, 2.0};
    engine::Simulation sim(s);
    sim.advance_to(1.0);
    const Eigen::AngleAxisd turned(sim.wall_turn(0));
    CHECK(turned.angle() == Approx(2.0 * sim.time()).epsilon(1e-9));
    CHECK(std::abs(std::abs(turned.axis().z()) - 1.0) < 1e-12);
  }
  SECTION("about no principal axis: angular momentum is kept exactly, energy to the scheme's accuracy") {
    s.walls[0].body->angular_velocity = {1.0, 0.5, 2.0};
    engine::Simulation sim(s);
    const auto energy_and_momentum = [&] {
      // L from omega: L = R I R^T omega, I the cuboid's moments along its (initially world) axes.
      const Eigen::Matrix3d r = sim.wall_turn(0).toRotationMatrix();
      const double a = 2 * kBoxHalf[0], b = 2 * kBoxHalf[1], c = 2 * kBoxHalf[2];
      const Vec3 moments(kBoxMass * (b * b + c * c) / 12, kBoxMass * (a * a + c * c) / 12, kBoxMass * (a * a + b * b) / 12);
      const Vec3 omega = sim.wall_angular_velocity(0);
      const Vec3 momentum = r * moments.cwiseProduct(r.transpose() * omega);
      return std::make_pair(0.5 * omega.dot(momentum), momentum);
    };
    const auto [energy0, momentum0] = energy_and_momentum();
    sim.advance_to(1.0);
    const auto [energy1, momentum1] = energy_and_momentum();
    CHECK((momentum1 - momentum0).norm() < 1e-12 * momentum0.norm());
    CHECK(energy1 == Approx(energy0).epsilon(1e-6));
    CHECK(Eigen::AngleAxisd(sim.wall_turn(0)).angle() > 1.0);  // it did turn
  }
}

TEST_CASE("a tilted box dropped on fixed supports turns flat and rests with its weight carried",
          "[engine][rigid-wall]") {
  // Tilted by 3 degrees about x about its centre: its low edge 1.6 mm lower than the bottom's centre, 2.4 mm
  // above the supports; that edge lands first.
  const double bottom = 2.0 * kRadius + 0.004;
  engine::Scene s = scene_with_box({false, false, true}, bottom);
  add_supports(s, true);
  auto& mesh = std::get<engine::MeshShape>(s.walls[0].shape).mesh;
  const Vec3 centre(0.0, 0.0, bottom + kBoxHalf[2]);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(3.0 * M_PI / 180.0, Vec3::UnitX()).toRotationMatrix();
  for (Vec3& v : mesh.vertices) v = centre + tilt * (v - centre);
  s.walls[0].body->free_rotation = true;
  s.walls[0].torque_point = centre;  // its centre of mass: torque reported about it
  engine::Simulation sim(s);
  sim.advance_to(0.8);
  // The box's own up direction, turned since t = 0, is the world's again.
  const Vec3 up = sim.wall_turn(0).toRotationMatrix() * tilt * Vec3::UnitZ();
  CHECK(std::acos(std::min(1.0, up.z())) < 1e-3);
  CHECK(sim.wall_angular_velocity(0).norm() < 1e-3);
  CHECK(sim.wall_loads()[0].force.z() == Approx(kBoxMass * kGravity).epsilon(2e-3));
  // At rest the supports' pushes have no moment about the centre of mass (the box does not turn: dL/dt = 0).
  CHECK(sim.wall_loads()[0].torque.norm() < 1e-3);
}

TEST_CASE("a free wall without a mass and a fixed particle with a velocity are refused", "[engine][rigid-wall]") {
  engine::Scene massless = scene_with_box({false, false, true}, 0.05);
  massless.walls[0].body->mass = 0.0;
  CHECK_THROWS_WITH(engine::Simulation(massless), Catch::Contains("walls/0/body/mass"));
  engine::Scene moving = scene_with_box({false, false, false}, 0.05);
  add_supports(moving, true);
  moving.particles[4].velocity = {0.0, 0.0, -1.0};
  CHECK_THROWS_WITH(engine::Simulation(moving), Catch::Contains("particles/4: a fixed particle cannot have a velocity"));
  engine::Scene no_body = test::one_material_scene(0.5, 0.5, 0.0);
  no_body.particles.push_back(test::sphere({0.0, 0.0, 0.5}, kRadius));
  no_body.walls.push_back(test::floor_plane());
  engine::Simulation plain(no_body);
  CHECK_THROWS_AS(plain.set_wall_load(0, Vec3::Zero()), engine::SceneError);
}

// Guards and set-up errors: each must name what is wrong and where.
#include <catch2/catch.hpp>
#include <limits>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using Catch::Matchers::Contains;
using engine::Vec3;

TEST_CASE("overlapping initial positions stop the run naming both particles", "[guards]") {
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.0);
  s.particles = {test::sphere(Vec3(0, 0, 0), 0.01), test::sphere(Vec3(0.01, 0, 0), 0.01)};  // 50% overlap
  REQUIRE_THROWS_AS(engine::Simulation(s), engine::SimulationError);
  REQUIRE_THROWS_WITH(engine::Simulation(s), Contains("particle 0") && Contains("particle 1") &&
                                                 Contains("initial positions overlap"));
}

TEST_CASE("a time step far too large stops the run and says so", "[guards]") {
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.0);
  s.time.time_step = 2e-4;  // about 17 Rayleigh times of a 10 mm sphere
  // Closing at 40 m/s, the pair overlaps by 0.8 of a radius within one step.
  s.particles = {test::sphere(Vec3(-0.0101, 0, 0), 0.01, Vec3(20, 0, 0)),
                 test::sphere(Vec3(0.0101, 0, 0), 0.01, Vec3(-20, 0, 0))};
  engine::Simulation sim(s);
  CHECK_THAT(sim.warnings().at(0), Contains("Rayleigh"));
  REQUIRE_THROWS_WITH(sim.advance_to(0.01), Contains("time step"));
}

TEST_CASE("particles leaving the domain are removed, counted, and stop the run past the limit", "[guards]") {
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.0);
  s.domain.min = Vec3::Constant(-0.1);
  s.domain.max = Vec3::Constant(0.1);
  s.domain.max_lost_fraction = 0.3;
  for (int k = 0; k < 4; ++k) s.particles.push_back(test::sphere(Vec3(0.03 * k - 0.045, 0, 0), 0.01));
  s.particles[0].velocity = Vec3(0, 0, 1.0);  // leaves through the top at t = 0.1 s
  {
    engine::Simulation sim(s);
    sim.advance_to(0.2);
    REQUIRE(sim.lost_particles().size() == 1);
    CHECK(sim.lost_particles()[0].id == 0);
    CHECK(sim.lost_particles()[0].time == Approx(0.1).epsilon(0.01));
    CHECK(sim.lost_particles()[0].position.z() > 0.1);
  }
  s.particles[1].velocity = Vec3(0, -1.0, 0);  // a second one: 2 of 4 > 30%
  engine::Simulation sim(s);
  REQUIRE_THROWS_WITH(sim.advance_to(0.2), Contains("2 of 4") && Contains("max_lost_fraction"));
}

TEST_CASE("a pair of materials that can touch but has no interaction is refused by name", "[guards]") {
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.0);
  s.materials.push_back({"steel", 7800.0, 2.1e11, 0.3});
  engine::WallSpec w = test::floor_plane();
  w.material = 1;
  s.walls = {w};
  s.particles = {test::sphere(Vec3(0, 0, 0.05), 0.01)};
  REQUIRE_THROWS_AS(engine::Simulation(s), engine::SceneError);
  REQUIRE_THROWS_WITH(engine::Simulation(s), Contains("'ballast'") && Contains("'steel'"));
}

TEST_CASE("a refused batch of added particles leaves the simulation as it was, and able to go on", "[guards]") {
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.0);
  s.walls = {test::floor_plane()};
  s.particles = {test::sphere(Vec3(0, 0, 0.05), 0.01), test::sphere(Vec3(0.05, 0, 0.05), 0.01)};
  engine::Simulation sim(s);
  sim.advance_steps(10);
  // The second of the batch is bad: nothing of the batch may stay behind, not even the good first one.
  const std::vector<engine::ParticleSpec> batch = {test::sphere(Vec3(0.1, 0, 0.05), 0.01),
                                                   test::sphere(Vec3(0.15, 0, 0.05), -0.01)};
  REQUIRE_THROWS_WITH(sim.add_particles(batch), Contains("particles/3/radius") && Contains("must be > 0"));
  std::vector<engine::ParticleSpec> bad_template = {test::sphere(Vec3(0.1, 0, 0.05), 0.01)};
  bad_template[0].clump_template = 7;  // no template 7 in this scene
  REQUIRE_THROWS_WITH(sim.add_particles(bad_template), Contains("particles/2/template"));
  // A position at infinity is refused too (before, it hung sizing the neighbour grid).
  const std::vector<engine::ParticleSpec> far = {
      test::sphere(Vec3(std::numeric_limits<double>::infinity(), 0, 0.05), 0.01)};
  REQUIRE_THROWS_WITH(sim.add_particles(far), Contains("particles/2/position") && Contains("finite"));
  std::vector<engine::ParticleSpec> unknown = {test::sphere(Vec3(0.1, 0, 0.05), 0.01)};
  unknown[0].material = 5;
  REQUIRE_THROWS_WITH(sim.add_particles(unknown), Contains("particles/2/material: unknown material index 5"));
  CHECK(sim.particles().size() == 2);
  CHECK(sim.spheres().position.size() == 2);
  // It goes on as the same scene without the refused calls does, to the bit.
  engine::Simulation twin(s);
  twin.advance_steps(10);
  sim.advance_steps(500);
  twin.advance_steps(500);
  for (std::size_t i = 0; i < 2; ++i) CHECK(sim.particles().position[i] == twin.particles().position[i]);
  // And a good batch is still taken.
  sim.add_particles({test::sphere(Vec3(0.1, 0, 0.05), 0.01)});
  CHECK(sim.particles().size() == 3);
  sim.advance_steps(10);
}

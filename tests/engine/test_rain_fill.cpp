// Rain filling a cylinder: settled, inside the walls, graded as asked, at a physical packing density.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/rain_fill.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {

// A tube of radius 60 mm on a floor, ballast material at the reduced modulus of the repose test.
engine::Scene tube_scene(double radius) {
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.1);
  s.materials[0].youngs_modulus = 5.45e8;
  s.gravity = Vec3(0, 0, -9.81);
  engine::WallSpec tube;
  tube.shape = engine::CylinderShape{Vec3::Zero(), Vec3::UnitZ(), radius, 0.3};
  s.walls = {test::floor_plane(), tube};
  s.domain.min = Vec3(-0.5, -0.5, -0.05);
  s.domain.max = Vec3(0.5, 0.5, 2.0);
  s.threads = 2;
  s.min_items_to_share = 0;  // share the loops even at this size, so the fill is tested on two threads
  return s;
}

engine::FillSpec tube_fill(double radius) {
  engine::FillSpec fill;
  fill.region.radius = radius;
  fill.grading = engine::grading_from_sieve_curve({0.010, 0.013, 0.016}, {0.0, 40.0, 100.0}, "test band");
  fill.seed = 3;
  return fill;
}

}  // namespace

TEST_CASE("spheres rained into a tube settle inside it at a random-packing density", "[fill]") {
  const double radius = 0.06;
  engine::Scene scene = tube_scene(radius);
  engine::FillSpec fill = tube_fill(radius);
  fill.target_height = 0.08;
  engine::prepare_fill_scene(scene, fill);
  engine::Simulation sim(scene);
  const engine::FillResult r = engine::rain_fill(sim, scene, fill);
  INFO(r.particles << " spheres, " << r.mass << " kg, fill height " << r.fill_height << " m, bulk density "
                   << r.bulk_density << " kg/m^3, settled at " << r.settled_at << " s");
  CHECK(r.kinetic_energy_per_mass <= fill.settle_kinetic_energy);
  CHECK(r.fill_height >= 0.08);
  CHECK(sim.lost_particles().empty());
  const auto& p = sim.particles();
  for (std::size_t b = 0; b < p.size(); ++b) {
    CHECK(std::hypot(p.position[b].x(), p.position[b].y()) + p.radius[b] < radius + 0.002);
  }
  // Packing fraction of spheres poured into a tube 9 diameters wide: random loose packing is 0.55-0.60
  // in bulk (Onoda & Liniger 1990; Scott 1960), less near walls and under a rough top surface measured at
  // its highest particle; so between 0.40 and 0.64 (random close packing, Scott & Kilgour 1969).
  const double packing = r.bulk_density / 2600.0;
  CHECK(packing > 0.40);
  CHECK(packing < 0.64);
  // The grading by mass: target 0, 40, 100 % passing at 10, 13, 16 mm, within 3 points.
  for (std::size_t k = 0; k < r.sieve_sizes.size(); ++k) {
    CHECK(std::abs(r.realised_passing_pct[k] - r.target_passing_pct[k]) < 3.0);
  }
}

TEST_CASE("clumps rained into a tube to a target mass settle without tripping the overlap guard", "[fill][clump]") {
  const double radius = 0.06;
  engine::Scene scene = tube_scene(radius);
  scene.templates = {{"pair", {{Vec3(-0.25, 0, 0), 0.5}, {Vec3(0.25, 0, 0), 0.5}}}};
  engine::FillSpec fill = tube_fill(radius);
  fill.clump_template = 0;
  fill.target_mass = 0.5;
  engine::prepare_fill_scene(scene, fill);
  engine::Simulation sim(scene);
  const engine::FillResult r = engine::rain_fill(sim, scene, fill);
  INFO(r.particles << " clumps, " << r.mass << " kg, bulk density " << r.bulk_density << " kg/m^3");
  CHECK(r.mass >= 0.5);
  CHECK(r.mass < 0.5 + 2600 * 2 * std::pow(0.016, 3));  // overshoots by at most one particle
  CHECK(r.kinetic_energy_per_mass <= fill.settle_kinetic_energy);
  CHECK(sim.lost_particles().empty());
}

TEST_CASE("a fill under a ceiling inserts nothing reaching above it, and waits until it can",
          "[fill]") {
  // A lid 50 mm over the floor, facing down, in a fill to 25 mm of 10-16 mm spheres: the slab (two largest
  // stones deep, from half a stone above the highest particle) would reach past it once the bed is 10 mm
  // deep, while a 16 mm sphere fits under it until the bed is 26 mm deep.
  const double radius = 0.06, lid = 0.05;
  engine::Scene scene = tube_scene(radius);
  engine::WallSpec cover;
  cover.shape = engine::PlaneShape{Vec3(0, 0, lid), -Vec3::UnitZ()};
  scene.walls.push_back(cover);
  engine::FillSpec fill = tube_fill(radius);
  fill.target_height = 0.025;
  fill.insert_below = lid;
  engine::prepare_fill_scene(scene, fill);
  engine::Simulation sim(scene);
  const engine::FillResult r = engine::rain_fill(sim, scene, fill);
  CHECK(r.fill_height >= 0.025);
  CHECK(sim.lost_particles().empty());
  const auto& p = sim.particles();
  for (std::size_t b = 0; b < p.size(); ++b) CHECK(p.position[b].z() + p.radius[b] <= lid + 1e-3);

  // Without the ceiling the same fill inserts particles through the lid (the overlap guard stops it) or
  // above it, where they stay.
  engine::Scene open = tube_scene(radius);
  open.walls.push_back(cover);
  engine::FillSpec no_ceiling = tube_fill(radius);
  no_ceiling.target_height = 0.025;
  engine::prepare_fill_scene(open, no_ceiling);
  engine::Simulation unbounded(open);
  bool passed_the_lid = false;
  try {
    engine::rain_fill(unbounded, open, no_ceiling);
    for (std::size_t b = 0; b < unbounded.particles().size(); ++b)
      passed_the_lid = passed_the_lid || unbounded.particles().position[b].z() > lid;
  } catch (const std::exception&) {
    passed_the_lid = true;
  }
  CHECK(passed_the_lid);
}

// Normal contact: restitution and Hertz contact duration against analytic values.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {

struct Collision {
  double restitution;       // measured: separation speed / approach speed
  double contact_duration;  // s, steps with overlap times dt
};

// Two equal spheres approach head-on at `speed` (relative) and separate.
Collision head_on(double restitution, double speed, double rayleigh_fraction) {
  const double radius = 0.01;
  engine::Scene s = test::one_material_scene(restitution, 0.5, 0.0);
  s.time.rayleigh_fraction = rayleigh_fraction;
  s.particles = {test::sphere(Vec3(-radius - 1e-5, 0, 0), radius, Vec3(0.5 * speed, 0, 0)),
                 test::sphere(Vec3(radius + 1e-5, 0, 0), radius, Vec3(-0.5 * speed, 0, 0))};
  engine::Simulation sim(s);
  int contact_steps = 0;
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    sim.step();
    const auto& p = sim.particles();
    const bool touching = (p.position[1] - p.position[0]).norm() < 2 * radius;
    if (touching) {
      touched = true;
      ++contact_steps;
    } else if (touched) {
      break;
    }
  }
  const auto& p = sim.particles();
  return {(p.velocity[1].x() - p.velocity[0].x()) / speed, contact_steps * sim.time_step()};
}

}  // namespace

TEST_CASE("head-on collisions rebound with the set restitution", "[contact]") {
  // Expected: the set e within 2% (issue 2). With the damping prefactor 2 sqrt(5/6) of Eq. (14) in both
  // Eqs. (13) and (14) the measured e is 0.500, 0.720, 0.900; Eq. (13)'s printed 2 sqrt(5/3) would give
  // 0.366, 0.627, 0.862 (same ODE solved independently).
  for (double e : {0.5, 0.72, 0.9}) {
    const Collision c = head_on(e, 1.0, 0.05);
    INFO("set e = " << e << ", measured " << c.restitution);
    CHECK(c.restitution == Approx(e).epsilon(0.02));
  }
}

TEST_CASE("elastic contact lasts the Hertz contact time", "[contact]") {
  // Johnson, Contact Mechanics (1985), Eq. (11.24): t = 2.87 (m*^2 / (R* E*^2 v))^(1/5).
  const double radius = 0.01, speed = 1.0;
  const engine::Material m = test::paper_ballast();
  const double mass = m.density * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
  const double m_eff = mass / 2, r_eff = radius / 2;
  const double e_eff = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  const double expected = 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * speed), 0.2);
  const Collision c = head_on(1.0, speed, 0.01);
  INFO("Hertz " << expected << " s, measured " << c.contact_duration << " s");
  CHECK(c.contact_duration == Approx(expected).epsilon(0.03));
  CHECK(c.restitution == Approx(1.0).epsilon(0.002));  // no damping: energy is conserved
}

TEST_CASE("a sphere dropped on the floor plane rebounds with the set restitution", "[contact][walls]") {
  // Expected: the set e within 2% (issue 2); the wall counts as infinite radius and mass.
  for (double e : {0.5, 0.9}) {
    engine::Scene s = test::one_material_scene(e, 0.5, 0.0);
    s.time.rayleigh_fraction = 0.05;
    s.walls = {test::floor_plane()};
    s.particles = {test::sphere(Vec3(0, 0, 0.0101), 0.01, Vec3(0, 0, -1.0))};
    engine::Simulation sim(s);
    bool touched = false;
    for (int k = 0; k < 100000; ++k) {
      sim.step();
      const bool touching = sim.particles().position[0].z() < 0.01;
      if (touching) touched = true;
      else if (touched) break;
    }
    INFO("set e = " << e);
    CHECK(sim.particles().velocity[0].z() == Approx(e).epsilon(0.02));
  }
}

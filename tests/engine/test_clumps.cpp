// Clumps: rigid bodies of overlapping spheres, against analytic rigid-body mechanics.
#include <catch2/catch.hpp>
#include <cstring>
#include <cmath>

#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {


// A flat 3 x 3 slab of spheres of radius r spaced 1.5 r (overlapping), one layer thick.
engine::ClumpTemplate slab(double r) {
  engine::ClumpTemplate t{"slab", {}};
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b) t.spheres.push_back({Vec3(1.5 * r * a, 1.5 * r * b, 0), r});
  return t;
}

}  // namespace

TEST_CASE("a two-sphere clump has the mass and inertia of the union", "[clump][bodies]") {
  // Two spheres of radius R with centres R apart. Analytic union (two spheres minus the lens of two caps of
  // height h = R/2, V_cap = pi h^2 (3R - h) / 3): V = 8/3 pi R^3 - 2 V_cap = (8/3 - 5/12) pi R^3 = 27/12 pi R^3.
  // Axial moment by discs, I_axial = pi rho int r(z)^4 / 2 dz over the union's profile, = (pi rho R^5)(...):
  // computed below by exact polynomial integration of the two spheres' discs.
  const double r = 0.01, rho = 2600.0;
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.0);
  s.templates = {{"pair", {{Vec3(-0.5 * r, 0, 0), r}, {Vec3(0.5 * r, 0, 0), r}}}};
  s.particles = {test::clump(0, Vec3::Zero())};
  engine::Simulation sim(s);
  const auto& b = sim.particles();
  const double volume = 27.0 / 12.0 * M_PI * r * r * r;
  CHECK(b.mass[0] == Approx(rho * volume).epsilon(0.01));
  // Axial (x) moment: 2 x integral over the right half x in [0, 1.5R] of disc moments of the sphere centred
  // at +R/2: pi/2 rho int_0^{1.5R} (R^2 - (x - R/2)^2)^2 dx = pi/2 rho R^5 [u - 2u^3/3 + u^5/5] from -1/2 to 1.
  auto f = [](double u) { return u - 2 * u * u * u / 3 + std::pow(u, 5) / 5; };
  const double axial = 2 * M_PI / 2 * rho * std::pow(r, 5) * (f(1.0) - f(-0.5));
  CHECK(b.inertia[0].minCoeff() == Approx(axial).epsilon(0.01));
  // Transverse moment about the centre: 2 x pi rho int (r(x)^4/4 + x^2 r(x)^2) dx over the right half.
  // With u = (x - R/2)/R: (u + 1/2)^2 (1 - u^2) = -u^4 - u^3 + 3/4 u^2 + u + 1/4.
  auto g = [](double u) {  // antiderivative of (1-u^2)^2/4 + (u + 1/2)^2 (1 - u^2)
    return (u - 2 * u * u * u / 3 + std::pow(u, 5) / 5) / 4 +
           (-std::pow(u, 5) / 5 - std::pow(u, 4) / 4 + u * u * u / 4 + u * u / 2 + u / 4);
  };
  const double transverse = 2 * M_PI * rho * std::pow(r, 5) * (g(1.0) - g(-0.5));
  CHECK(b.inertia[0].maxCoeff() == Approx(transverse).epsilon(0.01));
}

TEST_CASE("a one-sphere clump moves as the lone sphere does", "[clump][bodies]") {
  // Same sphere, same scene: dropped with spin onto a floor with friction and rolling friction.
  auto run = [](bool as_clump) {
    engine::Scene s = test::one_material_scene(0.6, 0.5, 0.1);
    s.materials[0].youngs_modulus = 5.45e8;
    s.gravity = Vec3(0, 0, -9.81);
    s.walls = {test::floor_plane()};
    engine::ParticleSpec p;
    if (as_clump) {
      s.templates = {{"one", {{Vec3::Zero(), 0.01}}}};
      p = test::clump(0, Vec3(0, 0, 0.03));
    } else {
      p = test::sphere(Vec3(0, 0, 0.03), 0.01);
    }
    p.velocity = Vec3(0.3, 0, 0);
    p.angular_velocity = Vec3(0, 20, 5);
    s.particles = {p};
    engine::Simulation sim(s);
    sim.advance_to(0.3);
    return std::make_pair(sim.particles().position[0], sim.particles().angular_velocity[0]);
  };
  const auto sphere = run(false);
  const auto clumped = run(true);
  CHECK((sphere.first - clumped.first).norm() < 1e-9);
  CHECK((sphere.second - clumped.second).norm() < 1e-6 * sphere.second.norm());
}

TEST_CASE("a freely spinning clump keeps its angular momentum and energy", "[clump][bodies]") {
  // Torque-free rigid body (Euler's equations): L is constant in the world frame and so is the kinetic
  // energy, even while an asymmetric body tumbles about its intermediate axis. Expected: both within 0.1%
  // over 1e4 steps (issue 3).
  engine::Scene s = test::one_material_scene(0.5, 0.5, 0.0);
  s.templates = {{"three", {{Vec3(0, 0, 0), 0.01}, {Vec3(0.012, 0, 0), 0.008}, {Vec3(0, 0.009, 0.004), 0.006}}}};
  engine::ParticleSpec p = test::clump(0, Vec3::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())));
  p.angular_velocity = Vec3(3.0, 40.0, 1.0);
  s.particles = {p};
  engine::Simulation sim(s);
  const Vec3 momentum = sim.particles().angular_momentum[0];
  const double energy = sim.kinetic_energy();
  const Eigen::Quaterniond start = sim.particles().orientation[0];
  for (int k = 0; k < 10000; ++k) sim.step();
  INFO("after " << sim.steps() << " steps, " << sim.time() << " s");
  CHECK((sim.particles().angular_momentum[0] - momentum).norm() < 1e-3 * momentum.norm());
  CHECK(sim.kinetic_energy() == Approx(energy).epsilon(1e-3));
  CHECK(sim.particles().orientation[0].angularDistance(start) > 0.1);  // it did turn
}

TEST_CASE("a slab-shaped clump dropped tilted comes to rest lying flat", "[clump][bodies]") {
  // A 3 x 3 x 1 slab released 20 degrees tilted, 1 cm above the floor: it must come to rest on its broad
  // face (the axis of the largest principal moment, its thin direction, vertical) with kinetic energy below
  // 1e-6 of the drop energy within 1.5 s.
  const double r = 0.01;
  engine::Scene s = test::one_material_scene(0.3, 0.5, 0.05);
  s.materials[0].youngs_modulus = 5.45e8;
  s.gravity = Vec3(0, 0, -9.81);
  s.walls = {test::floor_plane()};
  s.templates = {slab(r)};
  s.particles = {test::clump(0, Vec3(0, 0, 0.01 + r + 1.5 * r * std::sin(20 * M_PI / 180)),
                       Eigen::Quaterniond(Eigen::AngleAxisd(20 * M_PI / 180, Vec3::UnitX())))};
  engine::Simulation sim(s);
  const double drop_energy = sim.particles().mass[0] * 9.81 * sim.particles().position[0].z();
  sim.advance_to(1.5);
  INFO("kinetic energy " << sim.kinetic_energy() << " J of drop energy " << drop_energy << " J");
  CHECK(sim.kinetic_energy() < 1e-6 * drop_energy);
  // The body frame is principal with moments ascending: column 2 is the thin (largest-moment) axis.
  const Vec3 thin_axis = sim.particles().orientation[0].toRotationMatrix().col(2);
  CHECK(std::abs(thin_axis.z()) > std::cos(1.0 * M_PI / 180));
  CHECK(sim.particles().position[0].z() == Approx(r).epsilon(0.02));  // resting on its spheres
  // advance_to starts each next step's drift in the force pass; step by step gives the same bits.
  engine::Simulation stepped(s);
  while (stepped.time() + 0.5 * stepped.time_step() < 1.5) stepped.step();
  CHECK(stepped.steps() == sim.steps());
  CHECK(std::memcmp(stepped.particles().position[0].data(), sim.particles().position[0].data(), sizeof(Vec3)) == 0);
  CHECK(std::memcmp(stepped.particles().orientation[0].coeffs().data(), sim.particles().orientation[0].coeffs().data(),
                    4 * sizeof(double)) == 0);
}

// Sliding and rolling friction against the analytic motion of a sphere on a plane.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {

constexpr double kRadius = 0.01;
constexpr double kGravity = 9.81;

// A sphere resting on the floor z = 0 (placed at its static Hertz overlap so it does not bounce), with
// gravity tilted by `tilt` radians about the y axis (a plane inclined downhill toward +x).
engine::Scene sphere_on_floor(double static_friction, double rolling_friction, engine::RollingModel model,
                              const Vec3& velocity, const Vec3& angular_velocity, double tilt = 0.0) {
  engine::Scene s = test::one_material_scene(0.5, static_friction, rolling_friction, model);
  // The friction laws do not depend on stiffness; a softer material allows a 10x larger step.
  s.materials[0].youngs_modulus = 5.45e8;
  s.gravity = Vec3(kGravity * std::sin(tilt), 0, -kGravity * std::cos(tilt));
  s.walls = {test::floor_plane()};
  const engine::Material& m = s.materials[0];
  const double mass = m.density * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3);
  const double e_eff = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  // Eq. (8) solved for the overlap that carries the weight.
  const double rest_overlap =
      std::pow(3.0 * mass * kGravity * std::cos(tilt) / (4.0 * e_eff * std::sqrt(kRadius)), 2.0 / 3.0);
  auto p = test::sphere(Vec3(0, 0, kRadius - rest_overlap), kRadius, velocity);
  p.angular_velocity = angular_velocity;
  s.particles = {p};
  return s;
}

}  // namespace

TEST_CASE("a sliding sphere reaches pure rolling at 5/7 of its start speed", "[friction]") {
  // Analytic: friction mu m g decelerates v and spins up omega until v = omega R; angular momentum about
  // the contact line is conserved, so v_final = v0 / (1 + m R^2 / I) = 5/7 v0 for a solid sphere, reached
  // at t = 2 v0 / (7 mu g).
  const double v0 = 1.0, mu = 0.3;
  engine::Simulation sim(sphere_on_floor(mu, 0.0, engine::RollingModel::None, Vec3(v0, 0, 0), Vec3::Zero()));
  const double t_roll = 2.0 * v0 / (7.0 * mu * kGravity);
  sim.advance_to(2.0 * t_roll);
  const auto& p = sim.particles();
  CHECK(p.velocity[0].x() == Approx(5.0 / 7.0 * v0).epsilon(0.01));
  // Rolling without slip: the contact point is at rest.
  CHECK(p.velocity[0].x() - p.angular_velocity[0].y() * kRadius == Approx(0.0).margin(1e-3));
}

TEST_CASE("constant-torque rolling friction stops a rolling sphere as theory says", "[friction][rolling]") {
  // Analytic (rolling without slip, torque mu_r F_n R): a = (5/7) mu_r g, stop distance 7 v0^2 / (10 mu_r g).
  const double v0 = 0.5, mu_r = 0.1;
  engine::Simulation sim(sphere_on_floor(0.5, mu_r, engine::RollingModel::ConstantTorque, Vec3(v0, 0, 0),
                                         Vec3(0, v0 / kRadius, 0)));
  const double a = 5.0 / 7.0 * mu_r * kGravity;
  const double stop_time = v0 / a;
  sim.advance_to(0.5 * stop_time);
  const double measured_a = (v0 - sim.particles().velocity[0].x()) / sim.time();
  INFO("deceleration: analytic " << a << ", measured " << measured_a);
  CHECK(measured_a == Approx(a).epsilon(0.05));
  sim.advance_to(1.5 * stop_time);
  const double distance = sim.particles().position[0].x();
  INFO("stop distance: analytic " << 7 * v0 * v0 / (10 * mu_r * kGravity) << ", measured " << distance);
  CHECK(distance == Approx(7.0 * v0 * v0 / (10.0 * mu_r * kGravity)).epsilon(0.05));
  CHECK(std::abs(sim.particles().velocity[0].x()) < 1e-3);
}

TEST_CASE("on a slope below the rolling-friction angle a sphere comes to rest", "[friction][rolling]") {
  // tan(theta) = 0.05 < mu_r = 0.1: the resistance mu_r R m g cos(theta) exceeds the rolling moment
  // m g sin(theta) R, so static equilibrium exists (mu_s = 0.5 holds the contact from sliding).
  const double tilt = std::atan(0.05), mu_r = 0.1;
  SECTION("EPSD: the spring holds it still") {
    engine::Simulation sim(
        sphere_on_floor(0.5, mu_r, engine::RollingModel::ElasticPlastic, Vec3::Zero(), Vec3::Zero(), tilt));
    sim.advance_to(0.5);
    const double x_half = sim.particles().position[0].x();
    sim.advance_to(1.0);
    INFO("EPSD drift in the second half second: " << sim.particles().position[0].x() - x_half << " m");
    CHECK(std::abs(sim.particles().position[0].x() - x_half) < 1e-6);
    CHECK(sim.particles().velocity[0].norm() < 1e-5);
  }
  SECTION("CDT: rests or creeps slower than 1 mm/s") {
    // The constant torque has no elastic state: each step gravity starts a rotation and the capped torque
    // takes it back, so the sphere creeps rather than rests; measured here: 2.9e-5 m/s, below 1 mm/s.
    engine::Simulation sim(
        sphere_on_floor(0.5, mu_r, engine::RollingModel::ConstantTorque, Vec3::Zero(), Vec3::Zero(), tilt));
    sim.advance_to(0.5);
    const double x_half = sim.particles().position[0].x();
    sim.advance_to(1.0);
    const double creep = (sim.particles().position[0].x() - x_half) / 0.5;
    INFO("CDT creep speed " << creep << " m/s");
    CHECK(std::abs(creep) < 1e-3);
  }
}

TEST_CASE("a moving floor drags a resting sphere to 2/7 of its speed", "[friction][walls]") {
  // A belt moving at V under a sphere at rest: friction passes through the contact line, so angular
  // momentum about it is conserved; slip ends when v - omega R = V with v = (2/7) V (solid sphere).
  const double belt = 0.2;
  engine::Scene s = sphere_on_floor(0.4, 0.0, engine::RollingModel::None, Vec3::Zero(), Vec3::Zero());
  s.walls[0].velocity = Vec3(belt, 0, 0);
  engine::Simulation sim(s);
  sim.advance_to(0.1);
  CHECK(sim.particles().velocity[0].x() == Approx(2.0 / 7.0 * belt).epsilon(0.01));
}

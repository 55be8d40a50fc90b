// The rolling levers and the LIGGGHTS conventions, against the torques their equations give: a sphere
// rolling to rest on a plane, a sphere pair under a steady relative spin (the torque each body receives),
// and the spring models' first step and limit.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/contact_law.hpp"
#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::RollingLever;
using engine::RollingModel;
using engine::Vec3;

namespace {

constexpr double kGravity = 9.81;
constexpr double kYoungs = 5.45e8;

engine::Scene soft_scene(double rolling_friction, RollingModel model, RollingLever lever) {
  engine::Scene s = test::one_material_scene(0.5, 0.5, rolling_friction, model);
  s.materials[0].youngs_modulus = kYoungs;
  s.interactions[0].rolling_lever = lever;
  return s;
}

double effective_youngs(const engine::Material& m) {
  return m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
}

}  // namespace

TEST_CASE("a sphere rolling on a plane stops as theory says under either lever", "[rolling][conventions]") {
  // Rolling without slip under a resisting torque mu_r m g R: a = (5/7) mu_r g, stop distance
  // 7 v0^2 / (10 mu_r g) (as in test_friction.cpp). At a wall the contact lever is R - delta/2 and the
  // effective one R (LIGGGHTS takes R_i for a wall), which agree to delta/R ~ 1e-3 here.
  const auto lever = GENERATE(RollingLever::Contact, RollingLever::Effective);
  const auto cap = GENERATE(true, false);
  INFO("lever " << engine::rolling_lever_name(lever) << ", cap " << cap);
  const double radius = 0.01, v0 = 0.5, mu_r = 0.1;
  engine::Scene s = soft_scene(mu_r, RollingModel::ConstantTorque, lever);
  s.interactions[0].rolling_torque_cap = cap;
  s.gravity = Vec3(0, 0, -kGravity);
  s.walls = {test::floor_plane()};
  const double mass = s.materials[0].density * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
  const double rest_overlap = std::pow(
      3.0 * mass * kGravity / (4.0 * effective_youngs(s.materials[0]) * std::sqrt(radius)), 2.0 / 3.0);
  auto p = test::sphere(Vec3(0, 0, radius - rest_overlap), radius, Vec3(v0, 0, 0));
  p.angular_velocity = Vec3(0, v0 / radius, 0);
  s.particles = {p};
  engine::Simulation sim(s);
  const double a = 5.0 / 7.0 * mu_r * kGravity;
  sim.advance_to(0.5 * v0 / a);
  const double measured_a = (v0 - sim.particles().velocity[0].x()) / sim.time();
  CHECK(measured_a == Approx(a).epsilon(0.02));
  sim.advance_to(1.5 * v0 / a);
  CHECK(sim.particles().position[0].x() == Approx(7.0 * v0 * v0 / (10.0 * mu_r * kGravity)).epsilon(0.02));
}

TEST_CASE("a sphere pair under a steady relative spin: the constant torque each body receives",
          "[rolling][conventions]") {
  // Two spheres of radii 20 and 30 mm pressed together by a fixed overlap, spinning so that their surfaces
  // do not slip at the contact (a_i w_i + a_j w_j along n, a = R - delta/2), with a twist about n on i.
  // Eq. (18), contact lever: tau_i = -mu_r F_n a_i w/|w|, tau_j = +mu_r F_n a_j w/|w|.
  // LIGGGHTS cdt, effective lever: M = mu_r F_el R* w/|w| less its part along n; tau_i = -M, tau_j = +M.
  // Measured as I dw/dt over one short step (the torque barely changes within it).
  const auto lever = GENERATE(RollingLever::Contact, RollingLever::Effective);
  INFO("lever " << engine::rolling_lever_name(lever));
  const double r_i = 0.02, r_j = 0.03, overlap = 1e-4, mu_r = 0.2;
  engine::Scene s = soft_scene(mu_r, RollingModel::ConstantTorque, lever);
  s.time.time_step = 1e-7;
  const double a_i = r_i - overlap / 2, a_j = r_j - overlap / 2;
  const double spin = 20.0, twist = 15.0;
  auto pi = test::sphere(Vec3(r_i + r_j - overlap, 0, 0), r_i);
  auto pj = test::sphere(Vec3::Zero(), r_j);
  pi.angular_velocity = Vec3(twist, 0, spin / a_i);
  pj.angular_velocity = Vec3(0, 0, -spin / a_j);
  s.particles = {pi, pj};
  engine::Simulation sim(s);
  const Vec3 w0_i = sim.particles().angular_velocity[0], w0_j = sim.particles().angular_velocity[1];
  sim.step();
  const auto& b = sim.particles();
  const Vec3 torque_i = b.inertia[0].x() * (b.angular_velocity[0] - w0_i) / sim.time();
  const Vec3 torque_j = b.inertia[1].x() * (b.angular_velocity[1] - w0_j) / sim.time();

  const double effective_radius = r_i * r_j / (r_i + r_j);
  const double force =
      4.0 / 3.0 * effective_youngs(s.materials[0]) * std::sqrt(effective_radius) * std::pow(overlap, 1.5);
  const Vec3 w = w0_i - w0_j;
  Vec3 expected_i, expected_j;
  if (lever == RollingLever::Contact) {
    expected_i = -mu_r * force * a_i * w.normalized();
    expected_j = mu_r * force * a_j * w.normalized();
  } else {
    Vec3 moment = mu_r * force * effective_radius * w.normalized();
    moment.x() = 0.0;  // n = x
    expected_i = -moment;
    expected_j = moment;
  }
  INFO("torque on i " << torque_i.transpose() << ", expected " << expected_i.transpose());
  INFO("torque on j " << torque_j.transpose() << ", expected " << expected_j.transpose());
  CHECK((torque_i - expected_i).norm() < 1e-3 * expected_i.norm());
  CHECK((torque_j - expected_j).norm() < 1e-3 * expected_j.norm());
  if (lever == RollingLever::Effective) CHECK((torque_i + torque_j).norm() < 1e-3 * expected_i.norm());
}

TEST_CASE("the spring models under a steady relative spin: first step and limit", "[rolling][conventions]") {
  // The law itself, held at a constant relative spin w (rolling only, plus a twist that must not load the
  // spring). First step from rest: M = k_r w dt, damping -2 eta_r sqrt(I_r k_r) w for epsd and epsd3, none
  // for epsd2. k_r: epsd 2.25 S_n mu_r^2 R*^2 (Ai et al. Eq. 13), with the secant k_n = 2/3 S_n under
  // LIGGGHTS's basis; epsd3 its factor in place of 2.25; epsd2 k_t R*^2, k_t = 8 G* sqrt(R* delta) (Eq. 12).
  // After many steps the spring rides at mu_r R* F (Eq. 15): the contact lever hands body i M a_i / R*, the
  // effective lever M; under "absolute" the limit takes |F| even while F < 0.
  engine::Material m = test::paper_ballast();
  m.youngs_modulus = kYoungs;
  engine::Interaction in;
  in.restitution = 0.5;
  in.static_friction = 0.5;
  in.rolling_friction = 0.2;
  const double r_star = 0.012, overlap = 1e-4, dt = 1e-6, a_i = 0.0199, a_j = 0.0299;
  const double s_n = 2.0 * effective_youngs(m) * std::sqrt(r_star * overlap);
  engine::RollingGeometry g;
  g.normal = Vec3::UnitX();
  g.relative_angular_velocity = Vec3(7.0, 0.0, 3.0);  // 7 rad/s of twist about n
  g.lever_i = a_i;
  g.lever_j = a_j;
  g.effective_radius = r_star;
  g.rolling_inertia = 2e-5;
  g.normal_stiffness = s_n;
  engine::ContactForce contact;
  contact.normal_stiffness = s_n;
  contact.normal_force = contact.elastic_normal_force = s_n * overlap * 2.0 / 3.0;
  const Vec3 rolling(0.0, 0.0, 3.0);

  struct Case {
    RollingModel model;
    engine::RollingStiffnessBasis basis;
    double factor;
    double stiffness;  // k_r of the case, from its equation
    bool dashpot;
  };
  const engine::PairParameters base = engine::pair_parameters(m, m, in);
  const double k_t = 8.0 * base.effective_shear_modulus * std::sqrt(r_star * overlap);
  const double mu2r2 = in.rolling_friction * in.rolling_friction * r_star * r_star;
  const Case c =
      GENERATE_COPY(Case{RollingModel::ElasticPlastic, engine::RollingStiffnessBasis::Tangent, 2.25,
                         2.25 * s_n * mu2r2, true},
                    Case{RollingModel::ElasticPlastic, engine::RollingStiffnessBasis::Secant, 2.25,
                         1.5 * s_n * mu2r2, true},
                    Case{RollingModel::ElasticPlasticScaled, engine::RollingStiffnessBasis::Tangent, 4.0,
                         4.0 * s_n * mu2r2, true},
                    Case{RollingModel::ElasticPlasticNoDashpot, engine::RollingStiffnessBasis::Tangent, 2.25,
                         k_t * r_star * r_star, false});
  const auto lever = GENERATE(RollingLever::Contact, RollingLever::Effective);
  INFO("model " << engine::rolling_model_name(c.model) << ", basis "
                << engine::rolling_stiffness_basis_name(c.basis) << ", lever "
                << engine::rolling_lever_name(lever));
  in.rolling_model = c.model;
  in.rolling_stiffness_basis = c.basis;
  in.rolling_stiffness_factor = c.factor;
  in.rolling_lever = lever;
  const engine::PairParameters p = engine::pair_parameters(m, m, in);
  const double to_i = lever == RollingLever::Contact ? a_i / r_star : 1.0;
  const double to_j = lever == RollingLever::Contact ? a_j / r_star : 1.0;

  engine::RollingHistory history;
  const engine::RollingTorque first = engine::rolling_resistance(p, g, contact, history, dt);
  const double damping = c.dashpot ? 2.0 * 0.3 * std::sqrt(g.rolling_inertia * c.stiffness) : 0.0;
  const Vec3 expected = -(c.stiffness * dt + damping) * rolling;
  CHECK((first.on_i - expected * to_i).norm() < 1e-9 * expected.norm() * to_i);
  CHECK((first.on_j + expected * to_j).norm() < 1e-9 * expected.norm() * to_j);

  engine::RollingTorque steady;
  for (int k = 0; k < 2000000 && history.spring_torque.norm() <
                                     0.999999 * in.rolling_friction * r_star * contact.normal_force;
       ++k) {
    steady = engine::rolling_resistance(p, g, contact, history, dt);
  }
  steady = engine::rolling_resistance(p, g, contact, history, dt);
  const double limit = in.rolling_friction * r_star * contact.normal_force;
  CHECK(steady.on_i.z() == Approx(-limit * to_i).epsilon(1e-9));
  CHECK(steady.on_j.z() == Approx(limit * to_j).epsilon(1e-9));
  CHECK(steady.on_i.x() == 0.0);  // the twist never loads the spring

  SECTION("a pulling normal force: no limit when compressive, |F| when absolute") {
    engine::ContactForce pulling = contact;
    pulling.normal_force = -0.25 * contact.normal_force;
    engine::RollingHistory h = history;
    CHECK(engine::rolling_resistance(p, g, pulling, h, dt).on_i.norm() == 0.0);
    in.rolling_limit_force = engine::RollingLimitForce::Absolute;
    const engine::PairParameters absolute = engine::pair_parameters(m, m, in);
    h = history;
    CHECK(engine::rolling_resistance(absolute, g, pulling, h, dt).on_i.norm() ==
          Approx(0.25 * limit * to_i).epsilon(1e-9));
  }
}

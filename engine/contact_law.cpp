#include "engine/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ballast::engine {
namespace {

// Damping prefactor of Eqs. (13)-(14). The paper prints 2 sqrt(5/3) in Eq. (13) and 2 sqrt(5/6) in (14);
// with 2 sqrt(5/6) in both, two spheres colliding head-on rebound with the set restitution (set 0.5, 0.72,
// 0.9 -> measured 0.500, 0.720, 0.900; test "head-on collisions rebound with the set restitution"), while
// 2 sqrt(5/3) gives 0.366, 0.627, 0.862. The normal force is not clamped at zero before the overlap
// closes: clamping raises the realised restitution (set 0.5 -> 0.55), and EDEM-calibrated values would not
// carry over.
const double kDampingFactor = 2.0 * std::sqrt(5.0 / 6.0);

// Keeps a history vector in the current contact plane without changing its length, so a contact whose
// plane turns keeps its stored elongation (the usual treatment, e.g. LIGGGHTS' shear history).
Vec3 rotate_into_plane(const Vec3& v, const Vec3& normal) {
  const double length_sq = v.squaredNorm();
  if (length_sq == 0.0) return v;
  Vec3 in_plane = v - normal * normal.dot(v);
  const double in_plane_sq = in_plane.squaredNorm();
  if (in_plane_sq == 0.0) return Vec3::Zero();
  return in_plane * std::sqrt(length_sq / in_plane_sq);
}

}  // namespace

double damping_ratio_from_restitution(double restitution) {
  const double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
}

PairParameters pair_parameters(const Material& a, const Material& b, const Interaction& interaction) {
  PairParameters p;
  // Eq. (9).
  p.effective_youngs_modulus =
      1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
             (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  // Mindlin: 1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j, i.e. 2(2-nu)(1+nu)/E per side.
  p.effective_shear_modulus =
      1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() + (2.0 - b.poisson_ratio) / b.shear_modulus());
  p.damping_ratio = damping_ratio_from_restitution(interaction.restitution);
  p.static_friction = interaction.static_friction;
  p.rolling_friction = interaction.rolling_friction;
  p.rolling_model = interaction.rolling_friction > 0.0 ? interaction.rolling_model : RollingModel::None;
  p.rolling_stiffness_override = interaction.rolling_stiffness.value_or(0.0);
  p.rolling_damping_ratio = interaction.rolling_damping_ratio;
  return p;
}

ContactForce hertz_mindlin(const PairParameters& p, const ContactGeometry& g, TangentialHistory& history,
                           double dt) {
  const double sqrt_r_delta = std::sqrt(g.effective_radius * g.overlap);
  // Eq. (8): F_n = 4/3 E* sqrt(R*) delta^1.5 = 4/3 E* sqrt(R* delta) delta.
  const double elastic_normal = 4.0 / 3.0 * p.effective_youngs_modulus * sqrt_r_delta * g.overlap;
  const double normal_stiffness = 2.0 * p.effective_youngs_modulus * sqrt_r_delta;  // Eq. (17)
  const double tangential_stiffness = 8.0 * p.effective_shear_modulus * sqrt_r_delta;  // Eq. (12)
  // Eqs. (13)-(14): beta <= 0, so these coefficients are >= 0.
  const double normal_damping = -kDampingFactor * p.damping_ratio * std::sqrt(normal_stiffness * g.effective_mass);
  const double tangential_damping =
      -kDampingFactor * p.damping_ratio * std::sqrt(tangential_stiffness * g.effective_mass);

  const double normal_speed = g.normal.dot(g.relative_velocity);  // < 0 while approaching
  const Vec3 tangential_velocity = g.relative_velocity - g.normal * normal_speed;
  const double normal_force = elastic_normal - normal_damping * normal_speed;

  // Eq. (11): F_t = -S_t delta_t, the elongation accumulated in the current contact plane.
  history.displacement = rotate_into_plane(history.displacement, g.normal) + tangential_velocity * dt;
  Vec3 tangential = -tangential_stiffness * history.displacement - tangential_damping * tangential_velocity;
  const double coulomb_limit = p.static_friction * std::max(normal_force, 0.0);
  const double tangential_sq = tangential.squaredNorm();
  if (tangential_sq > coulomb_limit * coulomb_limit) {
    // Sliding: the force sits on the Coulomb cone, and the spring is shortened to carry it alone, so the
    // contact does not store energy it could not hold.
    tangential *= coulomb_limit / std::sqrt(tangential_sq);
    history.displacement = tangential_stiffness > 0.0 ? Vec3(-tangential / tangential_stiffness) : Vec3::Zero();
  }
  return {g.normal * normal_force + tangential, normal_force};
}

RollingTorque rolling_resistance(const PairParameters& p, const RollingGeometry& g, double normal_force,
                                 RollingHistory& history, double dt) {
  RollingTorque out;
  const double load = std::max(normal_force, 0.0);
  if (p.rolling_model == RollingModel::ConstantTorque) {
    // Eq. (18): tau_i = -mu_r F_n R_i w/|w|, with w the relative angular velocity of the pair.
    const double spin = g.relative_angular_velocity.norm();
    if (spin == 0.0 || load == 0.0) return out;
    const Vec3 direction = g.relative_angular_velocity / spin;
    double magnitude = p.rolling_friction * load;
    // A constant torque would overshoot through zero within a step and chatter; cap it so that this
    // contact alone can at most bring the relative rotation to rest in one step, never reverse it.
    const double spin_change_per_torque = dt * (g.lever_i * g.inverse_inertia_i + g.lever_j * g.inverse_inertia_j);
    if (magnitude * spin_change_per_torque > spin) magnitude = spin / spin_change_per_torque;
    out.on_i = -magnitude * g.lever_i * direction;
    out.on_j = magnitude * g.lever_j * direction;
    return out;
  }
  if (p.rolling_model == RollingModel::ElasticPlastic) {
    // Ai, Chen, Rotter & Ooi (2011), model C. Only the rolling part of the relative rotation loads the spring;
    // twisting about the normal is left out.
    const Vec3 rolling_velocity = g.relative_angular_velocity - g.normal * g.normal.dot(g.relative_angular_velocity);
    const double stiffness = p.rolling_stiffness_override > 0.0
                                 ? p.rolling_stiffness_override
                                 : 2.25 * g.normal_stiffness * p.rolling_friction * p.rolling_friction *
                                       g.rolling_radius * g.rolling_radius;  // Eq. (13), Ai et al.
    history.spring_torque = rotate_into_plane(history.spring_torque, g.normal) - stiffness * rolling_velocity * dt;
    const double limit = p.rolling_friction * g.rolling_radius * load;  // Eq. (15), Ai et al.
    const double spring_sq = history.spring_torque.squaredNorm();
    Vec3 torque = history.spring_torque;
    if (spring_sq > limit * limit) {
      // Fully mobilised: the spring torque rides at the limit and the dashpot is off (f = 0).
      history.spring_torque *= limit / std::sqrt(spring_sq);
      torque = history.spring_torque;
    } else {
      const double damping = 2.0 * p.rolling_damping_ratio * std::sqrt(g.rolling_inertia * stiffness);
      torque -= damping * rolling_velocity;
    }
    out.on_i = torque;
    out.on_j = -torque;
  }
  return out;
}

}  // namespace ballast::engine

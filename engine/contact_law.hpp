#pragma once
/// The contact laws: Hertz-Mindlin (no slip) with restitution damping and Coulomb friction, and the two
/// rolling-resistance models. Plain functions of the pair's parameters, the contact geometry and its
/// history, used alike by particle pairs and walls. The two per-contact laws are defined in this header so
/// the pair and wall loops inline them: square roots and divisions are what a contact costs, so each law
/// takes no more of them than its equations need.
#include <algorithm>
#include <cmath>

#include "engine/material.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// Constants of one interaction between two materials, computed once at set-up.
struct PairParameters {
  double effective_youngs_modulus = 0.0;  ///< E*, Eq. (9), Pa
  double effective_shear_modulus = 0.0;   ///< G*, 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j, Pa
  double damping_ratio = 0.0;             ///< beta, Eq. (16); <= 0
  /// sqrt(S_t / S_n) = sqrt(4 G* / E*), the same for every contact of the pair (Eqs. 12 and 17), so the
  /// tangential damping of Eq. (14) is the normal damping of Eq. (13) times this.
  double tangential_damping_scale = 0.0;
  double static_friction = 0.0;
  double rolling_friction = 0.0;
  RollingModel rolling_model = RollingModel::None;
  double rolling_stiffness_override = 0.0;  ///< EPSD k_r if > 0, N m/rad
  double rolling_damping_ratio = 0.3;       ///< EPSD eta_r
  RollingLever rolling_lever = RollingLever::Contact;
  bool rolling_torque_cap = true;
  RollingStiffnessBasis rolling_stiffness_basis = RollingStiffnessBasis::Tangent;
  double rolling_stiffness_factor = 2.25;
  RollingLimitForce rolling_limit_force = RollingLimitForce::Compressive;
  TangentialSpring tangential_spring = TangentialSpring::Rotate;
  /// No rolling model or the constant torque (either lever, capped or not), which the batched pair law
  /// computes; the spring models take the per-contact law.
  bool batched_rolling() const {
    return rolling_model == RollingModel::None || rolling_model == RollingModel::ConstantTorque;
  }
};

/// Effective moduli and damping of a pair of materials with the given interaction.
PairParameters pair_parameters(const Material& a, const Material& b, const Interaction& interaction);

/// Eq. (16): beta = ln e / sqrt(ln^2 e + pi^2).
double damping_ratio_from_restitution(double restitution);

/// Geometry and kinematics of one contact, seen from body i.
struct ContactGeometry {
  Vec3 normal = Vec3::UnitZ();            ///< unit, from body j toward body i
  double overlap = 0.0;                   ///< delta_n > 0, m
  double effective_radius = 0.0;          ///< R*, Eq. (10); a wall counts as infinite radius
  double effective_mass = 0.0;            ///< m*, Eq. (15); a wall counts as infinite mass
  Vec3 relative_velocity = Vec3::Zero();  ///< velocity of i's surface minus j's at the contact point, m/s
};

/// The tangential spring's elongation, kept per contact between steps.
struct TangentialHistory {
  Vec3 displacement = Vec3::Zero();  ///< m, in the contact plane
};

/// Force on body i from one contact (body j receives the opposite).
struct ContactForce {
  Vec3 force = Vec3::Zero();  ///< N
  double normal_force =
      0.0;  ///< N, the normal component (elastic plus damping); may be < 0 as the contact opens
  double normal_stiffness = 0.0;      ///< S_n = 2 E* sqrt(R* delta_n), Eq. (17), N/m
  double elastic_normal_force = 0.0;  ///< N, Eq. (8) alone: 4/3 E* sqrt(R*) delta_n^1.5
};

/// Hertz-Mindlin (no slip), Eqs. (8)-(17) of the seed paper, with the tangential force capped by
/// Coulomb's law. Updates the tangential history by one step of length dt.
ContactForce hertz_mindlin(const PairParameters& p, const ContactGeometry& g, TangentialHistory& history,
                           double dt);

/// Rolling kinematics of one contact.
struct RollingGeometry {
  Vec3 normal = Vec3::UnitZ();  ///< same as the contact's
  Vec3 relative_angular_velocity =
      Vec3::Zero();                ///< omega_i - omega_j (j a wall: its angular velocity), rad/s
  double lever_i = 0.0;            ///< distance from the contact point to i's centre of mass, m
  double lever_j = 0.0;            ///< the same for j; 0 for a wall
  double inverse_inertia_i = 0.0;  ///< 1/I_i, 1/(kg m^2)
  double inverse_inertia_j = 0.0;  ///< 1/I_j; 0 for a wall
  double effective_radius = 0.0;   ///< R* of the two touching spheres (the sphere's radius at a wall), m
  /// I_r, about the contact point (Ai et al. 2011, Eq. 12), kg m^2; only the elastic-plastic model reads it.
  double rolling_inertia = 0.0;
  double normal_stiffness = 0.0;  ///< S_n of the contact, N/m
};

/// The elastic part of the EPSD rolling torque, kept per contact.
struct RollingHistory {
  Vec3 spring_torque = Vec3::Zero();  ///< N m, on body i
};

/// Rolling-resistance torques on both bodies of a contact.
struct RollingTorque {
  Vec3 on_i = Vec3::Zero();
  Vec3 on_j = Vec3::Zero();
};

/// The rolling-resistance torque of the interaction's model and conventions for a contact carrying the
/// normal force `contact` (its total, and its elastic part).
RollingTorque rolling_resistance(const PairParameters& p, const RollingGeometry& g,
                                 const ContactForce& contact, RollingHistory& history, double dt);

// ---- Definitions of the per-contact laws (inline, see the top of the file) ----

namespace contact_detail {

// Damping prefactor of Eqs. (13)-(14). The paper prints 2 sqrt(5/3) in Eq. (13) and 2 sqrt(5/6) in (14);
// with 2 sqrt(5/6) in both, two spheres colliding head-on rebound with the set restitution (set 0.5, 0.72,
// 0.9 -> measured 0.500, 0.720, 0.900; test "head-on collisions rebound with the set restitution"), while
// 2 sqrt(5/3) gives 0.366, 0.627, 0.862. The normal force is not clamped at zero before the overlap
// closes: clamping raises the realised restitution (set 0.5 -> 0.55), and EDEM-calibrated values would not
// carry over.
inline constexpr double kDampingFactor = 1.8257418583505538;  // 2 sqrt(5/6)

// Keeps a history vector in the current contact plane without changing its length, so a contact whose
// plane turns keeps its stored elongation (the usual treatment, e.g. LIGGGHTS' shear history). The plane
// turns little in one step, so the length is restored by a series when the out-of-plane part u is tiny:
// sqrt(1 + u) = 1 + u/2 - u^2/8 + O(u^3), exact to rounding for u < 1e-6.
inline Vec3 rotate_into_plane(const Vec3& v, const Vec3& normal) {
  const double along = normal.dot(v);
  if (along == 0.0) return v;
  const Vec3 in_plane = v - normal * along;
  const double in_plane_sq = in_plane.squaredNorm();
  if (in_plane_sq == 0.0) return Vec3::Zero();
  const double u = along * along / in_plane_sq;  // |v|^2 / |in_plane|^2 - 1
  const double scale = u < 1e-6 ? 1.0 + u * (0.5 - 0.125 * u) : std::sqrt(1.0 + u);
  return in_plane * scale;
}

}  // namespace contact_detail

[[gnu::always_inline]] inline ContactForce hertz_mindlin(const PairParameters& p, const ContactGeometry& g,
                                                         TangentialHistory& history, double dt) {
  const double sqrt_r_delta = std::sqrt(g.effective_radius * g.overlap);
  // Eq. (8): F_n = 4/3 E* sqrt(R*) delta^1.5 = 4/3 E* sqrt(R* delta) delta.
  const double elastic_normal = 4.0 / 3.0 * p.effective_youngs_modulus * sqrt_r_delta * g.overlap;
  const double normal_stiffness = 2.0 * p.effective_youngs_modulus * sqrt_r_delta;     // Eq. (17)
  const double tangential_stiffness = 8.0 * p.effective_shear_modulus * sqrt_r_delta;  // Eq. (12)
  // Eqs. (13)-(14): beta <= 0, so these coefficients are >= 0.
  const double normal_damping =
      -contact_detail::kDampingFactor * p.damping_ratio * std::sqrt(normal_stiffness * g.effective_mass);
  const double tangential_damping = normal_damping * p.tangential_damping_scale;

  const double normal_speed = g.normal.dot(g.relative_velocity);  // < 0 while approaching
  const Vec3 tangential_velocity = g.relative_velocity - g.normal * normal_speed;
  const double normal_force = elastic_normal - normal_damping * normal_speed;

  // Eq. (11): F_t = -S_t delta_t, the elongation accumulated in the current contact plane.
  const Vec3 kept = p.tangential_spring == TangentialSpring::Rotate
                        ? contact_detail::rotate_into_plane(history.displacement, g.normal)
                        : Vec3(history.displacement - g.normal * g.normal.dot(history.displacement));
  history.displacement = kept + tangential_velocity * dt;
  Vec3 tangential = -tangential_stiffness * history.displacement - tangential_damping * tangential_velocity;
  const double coulomb_limit = p.static_friction * std::max(normal_force, 0.0);
  const double tangential_sq = tangential.squaredNorm();
  if (tangential_sq > coulomb_limit * coulomb_limit) {
    // Sliding: the force sits on the Coulomb cone, and the spring is shortened to carry it alone, so the
    // contact does not store energy it could not hold.
    tangential *= coulomb_limit / std::sqrt(tangential_sq);
    history.displacement =
        tangential_stiffness > 0.0 ? Vec3(tangential * (-1.0 / tangential_stiffness)) : Vec3::Zero();
  }
  return {g.normal * normal_force + tangential, normal_force, normal_stiffness, elastic_normal};
}

namespace contact_detail {

// Eq. (18): tau_i = -mu_r F_n R_i w/|w| and tau_j = +mu_r F_n R_j w/|w|, each body with its own lever, w the
// relative angular velocity of the pair.
[[gnu::always_inline]] inline RollingTorque constant_torque_contact(const PairParameters& p,
                                                                    const RollingGeometry& g, double load,
                                                                    double dt) {
  RollingTorque out;
  if (load == 0.0) return out;
  const double spin_sq = g.relative_angular_velocity.squaredNorm();
  if (spin_sq == 0.0) return out;
  const double spin = std::sqrt(spin_sq);
  double magnitude = p.rolling_friction * load;
  // A constant torque would overshoot through zero within a step and chatter; cap it so that this
  // contact alone can at most bring the relative rotation to rest in one step, never reverse it.
  const double spin_change_per_torque =
      dt * (g.lever_i * g.inverse_inertia_i + g.lever_j * g.inverse_inertia_j);
  if (p.rolling_torque_cap && magnitude * spin_change_per_torque > spin)
    magnitude = spin / spin_change_per_torque;
  const double per_spin = magnitude / spin;  // |tau| / |w|: the torque along -w without normalising w
  out.on_i = g.relative_angular_velocity * (-per_spin * g.lever_i);
  out.on_j = g.relative_angular_velocity * (per_spin * g.lever_j);
  return out;
}

// LIGGGHTS-PUBLIC rolling_model_cdt.h: M = mu_r (k_n delta_n) R* w/|w| with the elastic normal force, less
// its part along the normal (taken after dividing by the full |w|, as that code does); -M on i, +M on j.
[[gnu::always_inline]] inline RollingTorque constant_torque_effective(const PairParameters& p,
                                                                      const RollingGeometry& g, double load,
                                                                      double dt) {
  RollingTorque out;
  if (load == 0.0) return out;
  const double spin_sq = g.relative_angular_velocity.squaredNorm();
  if (spin_sq == 0.0) return out;
  const double spin = std::sqrt(spin_sq);
  double magnitude = p.rolling_friction * load * g.effective_radius;
  const double spin_change_per_torque = dt * (g.inverse_inertia_i + g.inverse_inertia_j);
  if (p.rolling_torque_cap && magnitude * spin_change_per_torque > spin)
    magnitude = spin / spin_change_per_torque;
  Vec3 moment = g.relative_angular_velocity * (magnitude / spin);
  moment -= g.normal * g.normal.dot(moment);
  out.on_i = -moment;
  out.on_j = moment;
  return out;
}

// The spring models: Ai, Chen, Rotter & Ooi (2011), model C (epsd), and LIGGGHTS's epsd2 and epsd3. The
// spring torque M is kept per contact at the lever R*; only the rolling part of the relative rotation loads
// it (twisting about the normal is left out). The contact lever hands body i the torque M R_i / R*, the
// effective lever M itself (and -M to j).
[[gnu::always_inline]] inline RollingTorque rolling_spring(const PairParameters& p, const RollingGeometry& g,
                                                           const ContactForce& contact,
                                                           RollingHistory& history, double dt) {
  const double load = p.rolling_limit_force == RollingLimitForce::Absolute
                          ? std::abs(contact.normal_force)
                          : std::max(contact.normal_force, 0.0);
  const Vec3 rolling_velocity =
      g.relative_angular_velocity - g.normal * g.normal.dot(g.relative_angular_velocity);
  double stiffness = p.rolling_stiffness_override;
  if (stiffness <= 0.0) {
    if (p.rolling_model == RollingModel::ElasticPlasticNoDashpot) {
      // LIGGGHTS rolling_model_epsd2.h: k_r = k_t R*^2, k_t = 8 G* sqrt(R* delta) = S_n 4 G*/E* (Eqs. 12,
      // 17).
      stiffness = contact.normal_stiffness * p.tangential_damping_scale * p.tangential_damping_scale *
                  g.effective_radius * g.effective_radius;
    } else {
      const double basis = p.rolling_stiffness_basis == RollingStiffnessBasis::Secant
                               ? contact.normal_stiffness * (2.0 / 3.0)
                               : contact.normal_stiffness;
      // Eq. (13), Ai et al., with its 2.25 (epsd) or the interaction's factor (epsd3).
      stiffness = p.rolling_stiffness_factor * basis * p.rolling_friction * p.rolling_friction *
                  g.effective_radius * g.effective_radius;
    }
  }
  history.spring_torque =
      rotate_into_plane(history.spring_torque, g.normal) - stiffness * rolling_velocity * dt;
  const double limit = p.rolling_friction * g.effective_radius * load;  // Eq. (15), Ai et al.
  const double spring_sq = history.spring_torque.squaredNorm();
  Vec3 torque = history.spring_torque;
  if (spring_sq > limit * limit) {
    // Fully mobilised: the spring torque rides at the limit and the dashpot is off (f = 0).
    history.spring_torque *= limit / std::sqrt(spring_sq);
    torque = history.spring_torque;
  } else if (p.rolling_model != RollingModel::ElasticPlasticNoDashpot) {
    const double damping = 2.0 * p.rolling_damping_ratio * std::sqrt(g.rolling_inertia * stiffness);
    torque -= damping * rolling_velocity;
  }
  RollingTorque out;
  if (p.rolling_lever == RollingLever::Effective) {
    out.on_i = torque;
    out.on_j = -torque;
  } else {
    const double per_lever = 1.0 / g.effective_radius;
    out.on_i = torque * (g.lever_i * per_lever);
    out.on_j = torque * (-g.lever_j * per_lever);
  }
  return out;
}

}  // namespace contact_detail

[[gnu::always_inline]] inline RollingTorque rolling_resistance(const PairParameters& p,
                                                               const RollingGeometry& g,
                                                               const ContactForce& contact,
                                                               RollingHistory& history, double dt) {
  if (p.rolling_model == RollingModel::ConstantTorque) {
    if (p.rolling_lever == RollingLever::Effective) {
      return contact_detail::constant_torque_effective(p, g, contact.elastic_normal_force, dt);
    }
    return contact_detail::constant_torque_contact(p, g, std::max(contact.normal_force, 0.0), dt);
  }
  if (has_rolling_spring(p.rolling_model)) return contact_detail::rolling_spring(p, g, contact, history, dt);
  return {};
}

}  // namespace ballast::engine

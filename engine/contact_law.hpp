#pragma once
/// The contact laws: Hertz-Mindlin (no slip) with restitution damping and Coulomb friction, and the two
/// rolling-resistance models. Plain functions of the pair's parameters, the contact geometry and its
/// history, used alike by particle pairs, walls and tests.
#include "engine/material.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// Constants of one interaction between two materials, computed once at set-up.
struct PairParameters {
  double effective_youngs_modulus = 0.0;  ///< E*, Eq. (9), Pa
  double effective_shear_modulus = 0.0;   ///< G*, 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j, Pa
  double damping_ratio = 0.0;             ///< beta, Eq. (16); <= 0
  double static_friction = 0.0;
  double rolling_friction = 0.0;
  RollingModel rolling_model = RollingModel::None;
  double rolling_stiffness_override = 0.0;  ///< EPSD k_r if > 0, N m/rad
  double rolling_damping_ratio = 0.3;       ///< EPSD eta_r
};

/// Effective moduli and damping of a pair of materials with the given interaction.
PairParameters pair_parameters(const Material& a, const Material& b, const Interaction& interaction);

/// Eq. (16): beta = ln e / sqrt(ln^2 e + pi^2).
double damping_ratio_from_restitution(double restitution);

/// Geometry and kinematics of one contact, seen from body i.
struct ContactGeometry {
  Vec3 normal = Vec3::UnitZ();          ///< unit, from body j toward body i
  double overlap = 0.0;                 ///< delta_n > 0, m
  double effective_radius = 0.0;        ///< R*, Eq. (10); a wall counts as infinite radius
  double effective_mass = 0.0;          ///< m*, Eq. (15); a wall counts as infinite mass
  Vec3 relative_velocity = Vec3::Zero();  ///< velocity of i's surface minus j's at the contact point, m/s
};

/// The tangential spring's elongation, kept per contact between steps.
struct TangentialHistory {
  Vec3 displacement = Vec3::Zero();  ///< m, in the contact plane
};

/// Force on body i from one contact (body j receives the opposite).
struct ContactForce {
  Vec3 force = Vec3::Zero();   ///< N
  double normal_force = 0.0;   ///< N, the normal component (elastic plus damping), >= 0 after clamping
};

/// Hertz-Mindlin (no slip), Eqs. (8)-(17) of the seed paper, with the tangential force capped by
/// Coulomb's law. Updates the tangential history by one step of length dt.
ContactForce hertz_mindlin(const PairParameters& p, const ContactGeometry& g, TangentialHistory& history,
                           double dt);

/// Rolling kinematics of one contact.
struct RollingGeometry {
  Vec3 normal = Vec3::UnitZ();                    ///< same as the contact's
  Vec3 relative_angular_velocity = Vec3::Zero();  ///< omega_i - omega_j (j a wall: its angular velocity), rad/s
  double lever_i = 0.0;         ///< distance from the contact point to i's centre of mass, m
  double lever_j = 0.0;         ///< the same for j; 0 for a wall
  double inverse_inertia_i = 0.0;  ///< 1/I_i, 1/(kg m^2)
  double inverse_inertia_j = 0.0;  ///< 1/I_j; 0 for a wall
  double rolling_radius = 0.0;     ///< R_r = R*, m
  double rolling_inertia = 0.0;    ///< I_r, about the contact point (Ai et al. 2011, Eq. 12), kg m^2
  double normal_stiffness = 0.0;   ///< S_n of the contact, N/m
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

/// The rolling-resistance torque of the interaction's model for a contact carrying `normal_force`.
RollingTorque rolling_resistance(const PairParameters& p, const RollingGeometry& g, double normal_force,
                                 RollingHistory& history, double dt);

}  // namespace ballast::engine

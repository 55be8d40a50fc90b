#include "engine/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ballast::engine {

double damping_ratio_from_restitution(double restitution) {
  const double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
}

PairParameters pair_parameters(const Material& a, const Material& b, const Interaction& interaction) {
  PairParameters p;
  // Eq. (9).
  p.effective_youngs_modulus = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                                      (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  // Mindlin: 1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j, i.e. 2(2-nu)(1+nu)/E per side.
  p.effective_shear_modulus =
      1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() + (2.0 - b.poisson_ratio) / b.shear_modulus());
  p.damping_ratio = damping_ratio_from_restitution(interaction.restitution);
  p.tangential_damping_scale = std::sqrt(4.0 * p.effective_shear_modulus / p.effective_youngs_modulus);
  p.static_friction = interaction.static_friction;
  p.rolling_friction = interaction.rolling_friction;
  p.rolling_model = interaction.rolling_friction > 0.0 ? interaction.rolling_model : RollingModel::None;
  p.rolling_stiffness_override = interaction.rolling_stiffness.value_or(0.0);
  p.rolling_damping_ratio = interaction.rolling_damping_ratio;
  p.rolling_lever = interaction.rolling_lever;
  p.tangential_spring = interaction.tangential_spring;
  p.rolling_torque_cap = interaction.rolling_torque_cap;
  p.rolling_stiffness_basis = interaction.rolling_stiffness_basis;
  p.rolling_stiffness_factor = interaction.rolling_model == RollingModel::ElasticPlasticScaled
                                   ? interaction.rolling_stiffness_factor
                                   : 2.25;
  p.rolling_limit_force = interaction.rolling_limit_force;
  return p;
}

}  // namespace ballast::engine

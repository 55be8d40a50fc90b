#pragma once
/// Materials, the interactions between pairs of them, and the rolling-resistance model table.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ballast::engine {

/// Intrinsic properties of a particle or wall material (SI).
struct Material {
  std::string name;
  double density = 2600.0;         ///< kg/m^3
  double youngs_modulus = 5.45e10;  ///< Pa
  double poisson_ratio = 0.24;      ///< -
  /// Eq. (19): G = E / (2 (1 + nu)).
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

/// How rolling resistance is modelled for a pair of materials.
enum class RollingModel : std::uint8_t {
  None,            ///< no rolling resistance
  ConstantTorque,  ///< "cdt": Eq. (18), directional constant torque (Sakaguchi 1993)
  ElasticPlastic,  ///< "epsd": elastic-plastic spring-dashpot, model C of Ai et al. 2011
};

/// The one table of rolling models and their names in scene files.
struct RollingModelName {
  const char* name;
  RollingModel model;
};
inline constexpr RollingModelName kRollingModels[] = {
    {"none", RollingModel::None},
    {"cdt", RollingModel::ConstantTorque},
    {"epsd", RollingModel::ElasticPlastic},
};
/// Looks a rolling model up by its scene-file name.
std::optional<RollingModel> rolling_model_from_name(std::string_view name);
/// The scene-file name of a rolling model.
const char* rolling_model_name(RollingModel model);

/// Contact parameters of one pair of materials (order of the two does not matter).
struct Interaction {
  std::uint32_t material_a = 0;
  std::uint32_t material_b = 0;
  double restitution = 0.5;       ///< coefficient of restitution e, 0 < e <= 1
  double static_friction = 0.5;   ///< Coulomb coefficient mu_s
  double rolling_friction = 0.0;  ///< mu_r (dimensionless; torque = mu_r F_n R)
  RollingModel rolling_model = RollingModel::ConstantTorque;
  std::optional<double> rolling_stiffness;  ///< EPSD k_r override, N m/rad; default 2.25 S_n mu_r^2 R_r^2
  double rolling_damping_ratio = 0.3;       ///< EPSD eta_r (Ai et al. 2011)
};

}  // namespace ballast::engine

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
  double density = 2600.0;          ///< kg/m^3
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
  /// "epsd2": LIGGGHTS's elastic-plastic spring without dashpot, k_r = k_t R*^2 (Iwashita & Oda 1998)
  ElasticPlasticNoDashpot,
  /// "epsd3": "epsd" with its stiffness prefactor (2.25 in Ai et al.) set by the interaction
  ElasticPlasticScaled,
};

/// True for the models with an elastic rolling spring (epsd, epsd2, epsd3).
constexpr bool has_rolling_spring(RollingModel m) {
  return m == RollingModel::ElasticPlastic || m == RollingModel::ElasticPlasticNoDashpot ||
         m == RollingModel::ElasticPlasticScaled;
}

/// Which lever turns a rolling model's moment into the torque each body receives. The same mu_r gives
/// different heaps under the two (the lever of two equal spheres differs by 2x), so every result names it.
enum class RollingLever : std::uint8_t {
  /// Each body's own distance from its centre of mass to the contact point (seed paper Eq. 18, EDEM): a
  /// clump's lever can be much longer than its sphere's radius, and the two bodies' torques differ.
  Contact,
  /// R* = R_i R_j / (R_i + R_j) of the two touching spheres (R_i against a wall), equal and opposite on the
  /// two bodies, with no part about the contact normal; the constant torque takes the elastic normal
  /// force only (LIGGGHTS-PUBLIC's rolling_model_cdt.h and rolling_model_epsd*.h).
  Effective,
};

/// What becomes of a contact's tangential spring when the contact plane turns between steps: turned into
/// the new plane keeping its length (ballast's default), or projected onto it, which shortens it by the
/// cosine of the turn (LIGGGHTS-PUBLIC's tangential_model_history.h). The two differ most in slow, creeping
/// flow, where contacts keep their springs for many steps while they roll.
enum class TangentialSpring : std::uint8_t { Rotate, Project };

/// Which normal stiffness scales the spring of epsd and epsd3: the tangent S_n = dF_n/d delta =
/// 2 E* sqrt(R* delta) (Eq. 17; Ai et al.'s k_n), or the secant k_n = F_n/delta = 4/3 E* sqrt(R* delta)
/// that LIGGGHTS passes to its rolling models (2/3 of the tangent).
enum class RollingStiffnessBasis : std::uint8_t { Tangent, Secant };

/// The normal force that sets the spring models' torque limit mu_r R* F: max(F_n, 0) of the elastic and
/// damping force, or |F_n| as LIGGGHTS takes it (they differ only while the damping pulls as a contact
/// opens).
enum class RollingLimitForce : std::uint8_t { Compressive, Absolute };

/// The one table of rolling models and their names in scene files.
struct RollingModelName {
  const char* name;
  RollingModel model;
};
inline constexpr RollingModelName kRollingModels[] = {
    {"none", RollingModel::None},
    {"cdt", RollingModel::ConstantTorque},
    {"epsd", RollingModel::ElasticPlastic},
    {"epsd2", RollingModel::ElasticPlasticNoDashpot},
    {"epsd3", RollingModel::ElasticPlasticScaled},
};
/// Looks a rolling model up by its scene-file name.
std::optional<RollingModel> rolling_model_from_name(std::string_view name);
/// The scene-file name of a rolling model.
const char* rolling_model_name(RollingModel model);
/// Scene-file names of the rolling conventions ("contact" | "effective", "tangent" | "secant",
/// "compressive" | "absolute") and their look-ups.
const char* rolling_lever_name(RollingLever lever);
std::optional<RollingLever> rolling_lever_from_name(std::string_view name);
const char* rolling_stiffness_basis_name(RollingStiffnessBasis basis);
std::optional<RollingStiffnessBasis> rolling_stiffness_basis_from_name(std::string_view name);
const char* rolling_limit_force_name(RollingLimitForce force);
std::optional<RollingLimitForce> rolling_limit_force_from_name(std::string_view name);
/// "rotate" | "project".
const char* tangential_spring_name(TangentialSpring spring);
std::optional<TangentialSpring> tangential_spring_from_name(std::string_view name);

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
  RollingLever rolling_lever = RollingLever::Contact;
  bool rolling_torque_cap = true;  ///< CDT: the torque may at most stop the relative rotation within a step
  RollingStiffnessBasis rolling_stiffness_basis = RollingStiffnessBasis::Tangent;  ///< epsd, epsd3
  double rolling_stiffness_factor =
      2.25;  ///< epsd3: k_r = factor k mu_r^2 R*^2 (epsd: 2.25, Ai et al. Eq. 13)
  RollingLimitForce rolling_limit_force = RollingLimitForce::Compressive;  ///< epsd, epsd2, epsd3
  TangentialSpring tangential_spring = TangentialSpring::Rotate;
};

}  // namespace ballast::engine

#include "engine/material.hpp"

namespace ballast::engine {

std::optional<RollingModel> rolling_model_from_name(std::string_view name) {
  for (const auto& entry : kRollingModels) {
    if (name == entry.name) return entry.model;
  }
  return std::nullopt;
}

const char* rolling_model_name(RollingModel model) {
  for (const auto& entry : kRollingModels) {
    if (entry.model == model) return entry.name;
  }
  return "unknown";
}

namespace {

template <typename E>
struct NamedValue {
  const char* name;
  E value;
};

constexpr NamedValue<RollingLever> kLevers[] = {{"contact", RollingLever::Contact},
                                                {"effective", RollingLever::Effective}};
constexpr NamedValue<RollingStiffnessBasis> kBases[] = {{"tangent", RollingStiffnessBasis::Tangent},
                                                        {"secant", RollingStiffnessBasis::Secant}};
constexpr NamedValue<RollingLimitForce> kLimitForces[] = {{"compressive", RollingLimitForce::Compressive},
                                                          {"absolute", RollingLimitForce::Absolute}};
constexpr NamedValue<TangentialSpring> kSprings[] = {{"rotate", TangentialSpring::Rotate},
                                                     {"project", TangentialSpring::Project}};

template <typename E, std::size_t N>
const char* name_of(const NamedValue<E> (&table)[N], E value) {
  for (const auto& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

template <typename E, std::size_t N>
std::optional<E> value_of(const NamedValue<E> (&table)[N], std::string_view name) {
  for (const auto& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

}  // namespace

const char* rolling_lever_name(RollingLever lever) { return name_of(kLevers, lever); }
std::optional<RollingLever> rolling_lever_from_name(std::string_view name) { return value_of(kLevers, name); }
const char* rolling_stiffness_basis_name(RollingStiffnessBasis basis) { return name_of(kBases, basis); }
std::optional<RollingStiffnessBasis> rolling_stiffness_basis_from_name(std::string_view name) {
  return value_of(kBases, name);
}
const char* rolling_limit_force_name(RollingLimitForce force) { return name_of(kLimitForces, force); }
const char* tangential_spring_name(TangentialSpring spring) { return name_of(kSprings, spring); }
std::optional<TangentialSpring> tangential_spring_from_name(std::string_view name) {
  return value_of(kSprings, name);
}
std::optional<RollingLimitForce> rolling_limit_force_from_name(std::string_view name) {
  return value_of(kLimitForces, name);
}

}  // namespace ballast::engine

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

}  // namespace ballast::engine

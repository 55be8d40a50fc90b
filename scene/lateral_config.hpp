#pragma once
/// Reading a lateral resistance test's CONFIG.json (schemas/lateral.schema.json): every field defaulted, SI
/// units.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/lateral_test.hpp"

namespace ballast::scene {

/// A lateral config as the engine runs it, with what the result reports beside it.
struct LateralConfig {
  engine::LateralTest test;
  std::string shape;  ///< "sphere", or the name of the template the particles are made of
  std::string sleeper;  ///< "prism", or the STL's path as the config gives it
  double stone_density = 2600.0;     ///< kg/m^3, the ballast's density as given
  double stone_volume_ratio = 1.0;   ///< the factor its density was raised by (stone_mass)
  double target_bulk_density = 1780.0;  ///< kg/m^3 of the surface layer
  double acceptance_at_2mm = 10000.0;   ///< N per sleeper
  std::string acceptance_source;
};

/// Validates `doc` against the lateral schema and builds the test; STL paths are relative to `base_dir`.
/// Throws SceneFileError pointing at the offending value.
LateralConfig parse_lateral_config(const nlohmann::json& doc, const std::string& base_dir);

/// A config file's exact bytes (hashed into the result) and the test they describe.
struct LateralConfigFile {
  std::string bytes;
  LateralConfig config;
};

/// Reads and parses a config file; STL paths are relative to its folder. Throws SceneFileError.
LateralConfigFile read_lateral_config(const std::string& path);

}  // namespace ballast::scene

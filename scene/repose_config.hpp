#pragma once
/// Reading a repose test's CONFIG.json (schemas/repose.schema.json): every field defaulted, SI units.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/repose_test.hpp"
#include "scene/json_fields.hpp"

namespace ballast::scene {

/// A repose config as the engine runs it, with what the result reports beside it.
struct ReposeConfig {
  engine::ReposeTest test;
  std::string shape;  ///< "sphere", or the name of the template the particles are made of
};

/// Validates `doc` against the repose schema and builds the test; STL paths are relative to `base_dir`.
/// Throws SceneFileError pointing at the offending value.
ReposeConfig parse_repose_config(const nlohmann::json& doc, const std::string& base_dir);

/// A config file's exact bytes (hashed into the result) and the test they describe.
struct ReposeConfigFile {
  std::string bytes;
  ReposeConfig config;
};

/// Reads and parses a config file; STL paths are relative to its folder. Throws SceneFileError.
ReposeConfigFile read_repose_config(const std::string& path);

}  // namespace ballast::scene

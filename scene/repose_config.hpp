#pragma once
/// Reading a repose test's CONFIG.json (schemas/repose.schema.json): every field defaulted, SI units.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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

/// A file a repose config names: the JSON pointer of the name (into the config) and the name as written.
struct NamedFile {
  std::string pointer;  ///< "/shape/stl" or "/templates/NAME/stl"
  std::string name;     ///< the path as the config gives it
};

/// Every file `doc` names (an STL stone in 'shape', then in 'templates' by name, then a lateral config's STL
/// sleeper), so that a caller can check them before a config is parsed and opens them. `doc` need not be
/// valid; unnamed parts are skipped.
std::vector<NamedFile> repose_config_files(const nlohmann::json& doc);

/// A config file's exact bytes (hashed into the result) and the test they describe.
struct ReposeConfigFile {
  std::string bytes;
  ReposeConfig config;
};

/// Reads and parses a config file; STL paths are relative to its folder. Throws SceneFileError.
ReposeConfigFile read_repose_config(const std::string& path);

}  // namespace ballast::scene

#pragma once
/// Writing a repose test's result folder: result.json (its fields are listed in the README) and
/// a copy of the config.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/repose_test.hpp"
#include "scene/repose_config.hpp"
#include "scene/result_writer.hpp"

namespace ballast::scene {

/// The result as stored in result.json: the angle and measurements ("no heap" gives null angles and the
/// reason), the inputs that matter (parameters, modulus, shape, config hash, engine version), the fill,
/// timings and the final particles.
nlohmann::json repose_result_to_json(const engine::ReposeResult& result, const ReposeConfig& config,
                                     const std::string& config_sha256);

/// Writes DIR/config.json (the config's bytes), DIR/snapshots/<label>.json (each a state_json) and then
/// DIR/result.json, each complete or absent; result.json lists the snapshots.
/// Throws std::runtime_error when the folder cannot be written.
void write_repose_result(const std::string& dir, const engine::ReposeResult& result, const ReposeConfig& config,
                         const std::string& config_bytes, const std::string& config_sha256);

}  // namespace ballast::scene

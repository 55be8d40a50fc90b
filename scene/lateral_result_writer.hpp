#pragma once
/// Writing a lateral test's result folder: result.json (the curve, its readings, the share of base, cribs and
/// shoulder, the bed), curve.csv (one row per sample, for a spreadsheet or R), the config and snapshots.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/lateral_test.hpp"
#include "scene/lateral_config.hpp"

namespace ballast::scene {

nlohmann::json lateral_result_to_json(const engine::LateralResult& result, const LateralConfig& config,
                                      const std::string& config_sha256);

/// The curve as CSV: a header of names with units, then one row per sample, every number round-trip exact.
std::string lateral_curve_csv(const engine::LateralResult& result);

/// Writes DIR/config.json, DIR/snapshots/<label>.json, DIR/curve.csv and then DIR/result.json, each
/// complete or absent; `measured`, unless null, goes into result.json as its `measured` block (the rounds
/// set beside the curve, loop/lateral_rounds.hpp). Throws std::runtime_error when the folder cannot be written.
void write_lateral_result(const std::string& dir, const engine::LateralResult& result, const LateralConfig& config,
                          const std::string& config_bytes, const std::string& config_sha256,
                          const nlohmann::json& measured = nullptr);

}  // namespace ballast::scene

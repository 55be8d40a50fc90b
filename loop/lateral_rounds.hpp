#pragma once
/// Measured lateral resistance rounds (field or laboratory pushes of a sleeper) set beside a simulated
/// force-displacement curve: per round, the root-mean-square difference over the displacements both cover
/// and the resistance at 2 mm, the value track engineers read.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/lateral_test.hpp"
#include "scene/measured_data.hpp"

namespace ballast::loop {

/// One round against the simulated curve.
struct RoundComparison {
  int label = 0;
  std::string condition;
  /// The round's readings within the simulated curve's span, where the curve is interpolated linearly.
  std::size_t points = 0;
  double from_m = 0.0, to_m = 0.0;  ///< the span compared
  std::optional<double> rmse_n;     ///< none when no reading falls within the curve's span
  std::optional<double> measured_at_2mm_n, simulated_at_2mm_n;  ///< none when outside the round or the curve
  /// Fields the round declares (its merged conditions, as JSON pointers) whose values differ from the run's
  /// config: the comparison is then of unlike tests, and says so.
  std::vector<std::string> differing_fields;
};

/// The force of a curve at `displacement` by linear interpolation between its samples, or none outside them.
std::optional<double> curve_force_at(const std::vector<engine::LateralSample>& curve, double displacement);

/// Every round of `rounds` against `result`'s curve. The simulated resistance at 2 mm is the test's reading
/// there (a straight-line fit over its window) when it has one, else the interpolated curve. `run_config` is
/// the config the run was made from, for the rounds' differing fields.
std::vector<RoundComparison> compare_rounds(const engine::LateralResult& result, const scene::MeasuredRounds& rounds,
                                            const nlohmann::json& run_config);

/// The comparison as result.json's `measured` block: the rounds' source and units, each round's curve in SI
/// units beside its figures, and what the figures mean.
nlohmann::json rounds_json(const scene::MeasuredRounds& rounds, const std::vector<RoundComparison>& comparisons);

}  // namespace ballast::loop

#pragma once
/// The catalogue of candidate effects: knobs of the repose or lateral config that a laboratory or a field
/// crew may have got other than it declared, each with its declared value, a plausible range and what it
/// moves.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace ballast::loop {

/// One knob: a field of the config, set to a value or scaled by a factor.
struct Knob {
  std::string name;     ///< "floor friction"
  std::string pointer;  ///< the config field, a JSON pointer: "/floor/static_friction"
  /// false: the knob's value replaces the field's; true: it multiplies each condition's declared value (a
  /// lift faster than declared by a factor, whatever speed each condition declares).
  bool scale = false;
  /// The value where a condition does not give the field (the repose schema's default); 1 for a scale.
  double declared = 0.0;
  /// Another field whose value is the default where a condition gives neither (the floor's restitution is
  /// the ballast's unless given); empty for none.
  std::string declared_from;
  double low = 0.0, high = 0.0;  ///< the plausible range (a factor's range for a scale)
  std::string moves;             ///< what it moves, for reports
  /// Not a candidate but one of the model's own (calibrated) parameters, free to move with every candidate,
  /// so that a bias the calibration absorbed is not mistaken for a missing effect.
  bool free = false;
  /// A free knob's derivative of the calibration's fitted response (its surface) at the optimum, per unit of
  /// the knob. When free knobs have one, they move jointly only along the calibration's solution set.
  std::optional<double> surface_gradient{};
};

/// The repose test's knobs: the ballast-floor friction, the tube wall's friction, the floor's restitution
/// and the actual lift speed against the declared one.
std::vector<Knob> repose_catalogue();

/// The lateral test's knobs: the ballast-sleeper friction, the bed's compaction (the friction it was rained
/// in at, which sets its density) and the actual push speed against the declared one. How the push is
/// driven (a constant speed or a jack's load steps) is not a number and so not a knob: a round's
/// `conditions` declare it.
std::vector<Knob> lateral_catalogue();

/// The catalogue of a kind of test ("repose" or "lateral").
std::vector<Knob> catalogue_of(const std::string& test);

/// A user's knob from "POINTER=LOW:HIGH[:DECLARED]" ("/cylinder/static_friction=0:0.6:0"), or
/// "POINTER*=LOW:HIGH" for a scale. Throws stats::InputError naming what is wrong.
Knob parse_knob(const std::string& text);

/// The knob's value in a condition: the field's value there, or the knob's declared value (1 for a scale).
double declared_value(const Knob& knob, const nlohmann::json& config);

/// `config` with the knob at `value`: the field set to it, or for a scale the declared value times it.
nlohmann::json with_knob(const nlohmann::json& config, const Knob& knob, double value);

}  // namespace ballast::loop

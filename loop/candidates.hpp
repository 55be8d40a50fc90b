#pragma once
/// The catalogue of candidate effects: knobs of the repose or lateral config that a laboratory or a field
/// crew may have got other than it declared, each with its declared value, a plausible range and what it
/// moves.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scene/measured_data.hpp"

namespace ballast::loop {

/// One knob: a field of the config, set to a value or scaled by a factor; or a discrete alternative to what
/// the conditions declare (a jack's load steps for a push at constant speed), a patch applied whole.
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
  /// A discrete knob's alternative: a JSON merge patch (RFC 7386) over each condition's config. Its value is
  /// then 0 (as declared) or 1 (the alternative); between them the comparison fits the weight of the
  /// alternative's effect, and an effect added is the alternative whole. Null for a numeric knob.
  nlohmann::json alternative = nullptr;

  bool discrete() const { return !alternative.is_null(); }
};

/// The repose test's knobs: the ballast-floor friction, the tube wall's friction, the floor's restitution
/// and the actual lift speed against the declared one.
std::vector<Knob> repose_catalogue();

/// The lateral test's numeric knobs: the ballast-sleeper friction, the bed's compaction (the friction it was
/// rained in at, which sets its density) and the actual push speed against the declared one.
std::vector<Knob> lateral_catalogue();

/// The lateral test's discrete knob: the rounds loaded by a jack in steps although they declare a push at
/// constant speed (the seed paper's explanation for two of its three field rounds, section 6.2). The jack's
/// steps are not declared, so they are sized from the data: kJackStepFraction of the rounds' mean plateau
/// each, up to three times it (the sleeper runs away before), each held kJackStepFraction of the mean
/// declared push's duration (distance over speed). One fraction for both, so that the 1 / kJackStepFraction
/// steps to the plateau take the declared push's duration. None where a condition already declares force
/// control, or without a plateau to size the steps from.
inline constexpr double kJackStepFraction = 0.125;
std::optional<Knob> jack_loading_knob(const std::vector<double>& plateaus_n, const std::vector<nlohmann::json>& configs);

/// The catalogue for a data set of a kind of test: the repose knobs, or the lateral ones with the jack's
/// steps sized from its rounds.
std::vector<Knob> catalogue_of(const scene::MeasuredDataSet& data);

/// The model's own candidates, for what the model may lack rather than what a laboratory got otherwise than
/// it declared: the stones' shape (ten-sphere clumps, `ballast_blocky`, where `model` has spheres), the
/// rolling torque's lever (the other of "contact" and "effective", which changes the rolling friction's
/// meaning) and Young's modulus as a factor (0.5-2) on the model's. `model` is the loop's model config (its
/// fields before the conditions'). A numeric knob the model does not give is at the schemas' default.
std::vector<Knob> model_catalogue(const nlohmann::json& model);

/// A loop's candidates in the order its reports give them: the catalogue's for the data set (if
/// `catalogue`), the model's own (if `model_candidates`), then `own` (the user's knobs and free parameters).
std::vector<Knob> loop_knobs(const scene::MeasuredDataSet& data, const nlohmann::json& model, bool catalogue,
                             bool model_candidates, const std::vector<Knob>& own);

/// A user's knob from "POINTER=LOW:HIGH[:DECLARED]" ("/cylinder/static_friction=0:0.6:0"),
/// "POINTER*=LOW:HIGH" for a scale, or "NAME={PATCH}" for a discrete alternative (a JSON merge patch over
/// each condition: 'jack={"push":{"control":"force","load_steps":[500,1000],"step_hold":2}}'). Throws
/// stats::InputError naming what is wrong.
Knob parse_knob(const std::string& text);

/// The knob's value in a condition: the field's value there, or the knob's declared value (1 for a scale, 0
/// for a discrete knob).
double declared_value(const Knob& knob, const nlohmann::json& config);

/// `config` with the knob at `value`: the field set to it, or for a scale the declared value times it; for
/// a discrete knob the alternative merged over it at 1, `config` as it is at 0 (other values throw
/// stats::InputError: an alternative is added whole).
nlohmann::json with_knob(const nlohmann::json& config, const Knob& knob, double value);

}  // namespace ballast::loop

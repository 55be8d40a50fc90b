#pragma once
/// Model comparison over the catalogue: each candidate knob run at two more values besides its declared
/// one, its best value fitted to every condition at once, the evidence against the model without it, and
/// the effect named, or "cannot tell" with the change these data could have shown.
#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "loop/candidates.hpp"
#include "loop/predictions.hpp"
#include "loop/residuals.hpp"

namespace ballast::loop {

/// The three values a knob is run at: its declared value and two others spanning its range (the declared
/// value's runs are the predictions); for a discrete knob {0, 0, 1} (see compare_candidates). Throws
/// stats::InputError for a declared value outside the range.
std::array<double, 3> knob_levels(const Knob& knob, double declared);

/// A discrete knob's sensitivity runs (the declared protocol and the alternative) are seeded with the
/// predictions' seeds plus this: fresh fills, paired between the two.
inline constexpr std::uint64_t kAlternativeSeedOffset = 1u << 20;

/// One sensitivity run: knob k at one of its two other levels, in one condition, with one seed.
struct SensitivityRun {
  std::size_t knob = 0, level = 0, condition = 0;  ///< level indexes knob_levels
  std::uint64_t seed = 0;
  nlohmann::json config;
};

/// The sensitivity runs for `knobs`, from the prediction runs (the same seeds: common random numbers). A
/// knob whose declared value differs between conditions is left out with a note: one value cannot stand for
/// it (it is a covariate of the data set, not a candidate).
struct SensitivityPlan {
  std::vector<Knob> knobs;                    ///< those kept
  std::vector<std::array<double, 3>> levels;  ///< per knob kept
  std::vector<std::size_t> declared_level;    ///< per knob kept: which level is the declared value
  std::vector<SensitivityRun> runs;
  std::vector<std::string> notes;
};
SensitivityPlan plan_sensitivities(const std::vector<PredictionRun>& predictions,
                                   const std::vector<Knob>& knobs);

/// What the comparison found for one candidate.
struct CandidateResult {
  Knob knob;
  std::array<double, 3> levels{};
  double declared = 0.0, best = 0.0;               ///< the knob's value: declared and fitted
  double interval_low = 0.0, interval_high = 0.0;  ///< 95% profile interval, within the range
  /// -2 log likelihood of the independent pair (H and mean L; at 2 mm and plateau) over the conditions, at the declared and the fitted value (the
  /// model's curve through its three levels), whose difference gives the interval.
  double chi2_declared = 0.0, chi2_best = 0.0;
  /// The squared score statistic of the residuals along the knob's sensitivity (chi-square(1) under the
  /// null): the evidence that names an effect.
  double evidence = 0.0;
  bool at_boundary = false;  ///< declared at an end of the range: a one-sided test
  double p = 1.0, p_holm = 1.0;
  bool significant = false;
  /// The smallest change of the knob from its declared value these data detect (at alpha over the
  /// candidates, power 0.8), from the sensitivity at the declared value.
  double detectable_change = 0.0;
  double held_out_before = 0.0, held_out_after = 0.0;  ///< leave-one-condition-out deviance
  /// How far the free parameters moved with the knob at its fitted value (in their units), in plan order.
  std::vector<double> free_shift;
};

/// The comparison's verdict.
struct Comparison {
  ObservableSet observables;                ///< of the conditions' tests
  std::vector<CandidateResult> candidates;  ///< in catalogue order, the free knobs left out
  std::vector<Knob> free;                   ///< the model's parameters allowed to move with each candidate
  /// They move only along the calibration's solution set (free knobs had a surface_gradient).
  bool free_on_surface = false;
  std::optional<std::size_t> named;         ///< the candidate with the best evidence, if significant
  std::vector<std::size_t>
      indistinguishable;  ///< other significant candidates fitting within 2 of its deviance
  std::string verdict;
  std::vector<std::string> notes;
};

/// `conditions` hold the measured tests and the predictions at the declared values; `predicted[k][c][l]`
/// the tests of knob k at level l in condition c (the declared level is the predictions themselves), all
/// observations of `observables`.
Comparison compare_candidates(
    const std::vector<ConditionData>& conditions, const SensitivityPlan& plan,
    const std::vector<std::vector<std::array<std::vector<Observations>, 3>>>& predicted,
    double alpha = 0.05, double power = 0.8, const ObservableSet& observables = repose_observables());

/// The value a named effect is added at: its fitted value, or 1 (the alternative whole) for a discrete knob.
double effect_value(const CandidateResult& r);

/// The comparison as JSON.
nlohmann::json comparison_json(const Comparison& comparison);

}  // namespace ballast::loop

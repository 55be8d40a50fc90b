#pragma once
/// How much the loop's shared seeds (common random numbers) cancel. A knob's sensitivity is the difference
/// between its runs at two levels; run with the same seeds, a fill's own luck appears at both levels and
/// drops out of the difference as far as the two are correlated. Measured on the sensitivity runs
/// themselves: each knob's runs at its two other levels, paired by seed, in each condition.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "loop/comparison.hpp"
#include "loop/predictions.hpp"

namespace ballast::loop {

/// One knob, condition and observable: its sensitivity runs at the two levels besides the declared one,
/// paired by seed (pairs where either run made no test are left out).
struct SeedPairing {
  std::size_t knob = 0, condition = 0;
  Observable observable = 0;
  std::size_t pairs = 0;
  double correlation = 0.0;  ///< of the paired observations; NaN when either level does not vary
  /// The sample variance of the paired differences over the sum of the two levels' variances: what the
  /// shared seeds leave of the variance of a difference of means, against independent seeds (1 - r for
  /// equal scatters; 1 means no cancelling, 0 all).
  double variance_ratio = 0.0;
};

/// Every knob, condition and observable with at least three pairs; `tests` are the sensitivity runs' in the
/// order of `plan.runs`.
std::vector<SeedPairing> seed_pairings(const SensitivityPlan& plan, const std::vector<PredictedTest>& tests,
                                       const ObservableSet& observables);

/// The pairings and, per observable, the mean variance ratio over knobs and conditions, for the report.
nlohmann::json seed_pairing_json(const std::vector<SeedPairing>& pairings, const SensitivityPlan& plan,
                                 const LoopInput& input);

}  // namespace ballast::loop

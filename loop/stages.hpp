#pragma once
/// The loop as stages of runs, for whoever makes the runs (`ballast loop` on its own threads, the job
/// service through its queue): the predictions (plan_predictions), the sensitivities of the candidates
/// (plan_sensitivities), and the effect added (effect_runs), each stage's heaps in the order of its plan.
/// What the stages' heaps make is the report, the same document whoever made the runs.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "loop/comparison.hpp"
#include "loop/predictions.hpp"
#include "loop/residuals.hpp"

namespace ballast::loop {

/// The sensitivity runs' observations by knob, condition and level, as compare_candidates takes them;
/// `tests` are in the order of `plan.runs`, and a run that made no test is left out.
std::vector<std::vector<std::array<std::vector<Observations>, 3>>> arrange_sensitivities(
    const SensitivityPlan& plan, std::size_t condition_count, const std::vector<PredictedTest>& tests);

/// Every config the sensitivities will run (each knob at each of its levels, in each condition) built as the
/// engine builds it, before any run: a knob that makes a config the engine refuses (a field the schema does
/// not have, a patch's bad value) is refused at once. `kind` is the data set's ("repose" or "lateral"), STL
/// names relative to `base_dir`. Throws stats::InputError naming the knob, its value, the condition and the
/// field.
void check_sensitivity_configs(const SensitivityPlan& plan, const std::string& kind, const std::string& base_dir);

/// Seeds of the runs that check an added effect are the predictions' seeds plus this: fresh fills, far from
/// the seeds an engine-made data set is filled with (`ballast synth` starts at 1001), so that no check
/// repeats a fill of the data it checks.
inline constexpr std::uint64_t kEffectSeedOffset = 1u << 21;

/// The prediction runs again with the knob at `value` and fresh seeds: the model with the effect added.
std::vector<PredictionRun> effect_runs(const std::vector<PredictionRun>& predictions, const Knob& knob,
                                       double value);

/// The effect added, as the report gives it: the residual analysis with the effect, the root mean square
/// residual of each observable over the conditions before and after, and the knob at its value.
nlohmann::json effect_added_json(const ResidualReport& before, const LoopInput& after_input,
                                 const ResidualReport& after, const Knob& knob, double value);

/// The root mean square over the conditions of one observable's residuals.
double rms_residual(const ResidualReport& report, Observable observable);

}  // namespace ballast::loop

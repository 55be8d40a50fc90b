#pragma once
/// The model's side of the loop: the runs a measured data set needs (each condition under the model, with
/// several seeds) and, from their heaps, each condition's data for the residual analysis.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "loop/residuals.hpp"
#include "scene/measured_data.hpp"

namespace ballast::loop {

/// One DEM run the predictions need.
struct PredictionRun {
  std::size_t condition = 0;  ///< index into the data set's conditions
  std::uint64_t seed = 0;
  nlohmann::json config;  ///< a whole repose config: the model's fields, the condition's over them, the seed
};

/// Every condition under the model with each seed. The same seeds serve every condition (common random
/// numbers: a condition's difference from another is then less noisy than its level). `model` is a repose
/// config object holding the model's own fields (its contact parameters, shape, stiffness); the condition's
/// declared fields are merged over it (RFC 7386). Throws stats::InputError for fewer than two seeds.
std::vector<PredictionRun> plan_predictions(const scene::MeasuredDataSet& data, const nlohmann::json& model,
                                            const std::vector<std::uint64_t>& seeds);

/// What one prediction run measured.
struct PredictedHeap {
  std::size_t condition = 0;
  bool heap = false;  ///< false: the run made no heap (it is left out and counted)
  double height_m = 0.0;
  std::vector<double> radii_m;
};

/// The residual analysis's input: each condition's measured and predicted observables and the covariates
/// (the numeric config fields that differ between conditions; a field given in some conditions only is left
/// out with a note, since its value elsewhere is a default this library does not know).
struct LoopInput {
  std::vector<ConditionData> conditions;
  std::vector<std::string> notes;
};
LoopInput loop_input(const scene::MeasuredDataSet& data, const std::vector<PredictedHeap>& predicted);

}  // namespace ballast::loop

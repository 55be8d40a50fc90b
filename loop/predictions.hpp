#pragma once
/// The model's side of the loop: the runs a measured data set needs (each condition under the model, with
/// several seeds) and, from what they measured (heaps or pushes), each condition's data for the residual
/// analysis.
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
  nlohmann::json config;  ///< a whole config of the data set's kind: the model's fields, the condition's, the seed
};

/// Every condition under the model with each seed. The same seeds serve every condition (common random
/// numbers: a condition's difference from another is then less noisy than its level). `model` is a config
/// object of the data set's kind (repose or lateral) holding the model's own fields (its contact
/// parameters, shape, stiffness); the condition's declared fields are merged over it (RFC 7386). Throws
/// stats::InputError for fewer than two seeds.
std::vector<PredictionRun> plan_predictions(const scene::MeasuredDataSet& data, const nlohmann::json& model,
                                            const std::vector<std::uint64_t>& seeds);

/// What one prediction run measured, as observables of its test's kind.
struct PredictedTest {
  std::size_t condition = 0;
  bool made = false;  ///< false: the run made no heap, or stopped before its push ended (left out and counted)
  Observations observed;
};
/// A repose run's heap (H in m, L_i in m), or none.
PredictedTest predicted_heap(std::size_t condition, bool heap, double height_m, const std::vector<double>& radii_m);
/// A lateral run's push read from its curve as the condition's measured rounds are (observe_push_curve).
PredictedTest predicted_push(std::size_t condition, const scene::MeasuredDataSet& data,
                             const std::vector<double>& displacement_m, const std::vector<double>& force_n);

/// The observables of a data set's kind of test.
const ObservableSet& observables_of(const scene::MeasuredDataSet& data);

/// The residual analysis's input: each condition's measured and predicted observables and the covariates
/// (the numeric config fields that differ between conditions; a field given in some conditions only is left
/// out with a note, since its value elsewhere is a default this library does not know).
/// A measured round that lacks a stretch the observables are read over throws scene::SceneFileError at it
/// ("/tests/3/displacement: no reading within ..."), as does a data set in which no condition has two
/// tests (at "/tests"); loop_input(data, {}) checks a data set so before any run is made.
struct LoopInput {
  ObservableSet observables;  ///< what the conditions' observations are
  std::vector<ConditionData> conditions;
  std::vector<std::string> notes;
};
LoopInput loop_input(const scene::MeasuredDataSet& data, const std::vector<PredictedTest>& predicted);

}  // namespace ballast::loop

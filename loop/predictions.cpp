#include "loop/predictions.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "scene/json_fields.hpp"
#include "stats/errors.hpp"

namespace ballast::loop {

using nlohmann::json;

std::vector<PredictionRun> plan_predictions(const scene::MeasuredDataSet& data, const json& model,
                                            const std::vector<std::uint64_t>& seeds) {
  if (seeds.size() < 2) throw stats::InputError("seeds: at least two, for the model's scatter");
  if (!model.is_object()) throw stats::InputError("model: a " + data.kind + " config object");
  std::vector<PredictionRun> runs;
  for (std::size_t c = 0; c < data.conditions.size(); ++c) {
    for (std::uint64_t seed : seeds) {
      PredictionRun run;
      run.condition = c;
      run.seed = seed;
      run.config = model;
      run.config.merge_patch(data.conditions[c].config);
      run.config["seed"] = seed;
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

PredictedTest predicted_heap(std::size_t condition, bool heap, double height_m, const std::vector<double>& radii_m) {
  PredictedTest t;
  t.condition = condition;
  t.made = heap;
  if (heap) t.observed = observe_heap(height_m, radii_m);
  return t;
}

PredictedTest predicted_push(std::size_t condition, const scene::MeasuredDataSet& data,
                             const std::vector<double>& displacement_m, const std::vector<double>& force_n) {
  PredictedTest t;
  t.condition = condition;
  t.made = true;
  t.observed = observe_push_curve(displacement_m, force_n, data.conditions.at(condition).push);
  return t;
}

const ObservableSet& observables_of(const scene::MeasuredDataSet& data) {
  return data.kind == "lateral" ? lateral_observables() : repose_observables();
}

namespace {

// A condition's measured tests as observables: its heaps, or its rounds read where the model's pushes are.
std::vector<Observations> measured_observations(const scene::MeasuredCondition& c) {
  std::vector<Observations> out;
  for (const scene::MeasuredHeap& h : c.heaps) out.push_back(observe_heap(h.height_m, h.radii_m));
  for (const scene::MeasuredRound& r : c.rounds) {
    try {
      out.push_back(observe_push_curve(r.displacement_m, r.force_n, c.push));
    } catch (const stats::InputError& error) {
      throw scene::SceneFileError("/tests/" + std::to_string(r.entry) + "/displacement", error.what());
    }
  }
  return out;
}

}  // namespace

LoopInput loop_input(const scene::MeasuredDataSet& data, const std::vector<PredictedTest>& predicted) {
  LoopInput in;
  in.observables = observables_of(data);
  // Fields that only set up a run, not a condition.
  static const std::set<std::string> plumbing = {"/seed", "/threads", "/directions"};
  std::vector<std::map<std::string, double>> fields;
  std::set<std::string> names;
  for (const scene::MeasuredCondition& c : data.conditions) {
    std::map<std::string, double> f;
    for (const auto& [pointer, value] : scene::numeric_fields(c.config)) {
      if (plumbing.count(pointer) == 0) f[pointer] = value;
      names.insert(pointer);
    }
    fields.push_back(std::move(f));
  }
  std::vector<std::string> covariates;
  for (const std::string& name : names) {
    if (plumbing.count(name)) continue;
    std::set<double> seen;
    bool everywhere = true;
    for (const auto& f : fields) {
      const auto it = f.find(name);
      if (it == f.end()) {
        everywhere = false;
      } else {
        seen.insert(it->second);
      }
    }
    if (!everywhere) {
      in.notes.push_back(name +
                         " is given in some conditions only: not used as a covariate (declare it in every "
                         "condition, or in `declared`, to test a trend against it)");
    } else if (seen.size() > 1) {
      covariates.push_back(name);
    }
  }

  std::vector<std::size_t> missing(data.conditions.size(), 0);
  if (std::none_of(data.conditions.begin(), data.conditions.end(),
                   [](const scene::MeasuredCondition& c) { return c.test_count() >= 2; })) {
    throw scene::SceneFileError("/tests", "no condition has two tests: the laboratory's scatter, against which "
                                          "every residual is weighed, is unknown (replicate a condition)");
  }
  for (std::size_t c = 0; c < data.conditions.size(); ++c) {
    ConditionData d;
    d.name = data.conditions[c].name;
    d.measured = measured_observations(data.conditions[c]);
    for (const std::string& name : covariates) d.covariates.emplace_back(name, fields[c].at(name));
    in.conditions.push_back(std::move(d));
  }
  for (const PredictedTest& p : predicted) {
    if (p.condition >= in.conditions.size()) throw stats::InputError("a prediction of an unknown condition");
    if (!p.made) {
      ++missing[p.condition];
      continue;
    }
    in.conditions[p.condition].predicted.push_back(p.observed);
  }
  const char* what = data.kind == "lateral" ? "stopped before the push ended" : "made no heap";
  for (std::size_t c = 0; c < missing.size(); ++c) {
    if (missing[c] > 0) {
      in.notes.push_back("condition '" + in.conditions[c].name + "': " + std::to_string(missing[c]) +
                         " prediction run(s) " + what + " and are left out");
    }
  }
  return in;
}

}  // namespace ballast::loop

#include "loop/predictions.hpp"

#include <map>
#include <set>

#include "stats/errors.hpp"

namespace ballast::loop {

using nlohmann::json;

std::vector<PredictionRun> plan_predictions(const scene::MeasuredDataSet& data, const json& model,
                                            const std::vector<std::uint64_t>& seeds) {
  if (seeds.size() < 2) throw stats::InputError("seeds: at least two, for the model's scatter");
  if (!model.is_object()) throw stats::InputError("model: a repose config object");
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

LoopInput loop_input(const scene::MeasuredDataSet& data, const std::vector<PredictedHeap>& predicted) {
  LoopInput in;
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
  for (std::size_t c = 0; c < data.conditions.size(); ++c) {
    ConditionData d;
    d.name = data.conditions[c].name;
    for (const scene::MeasuredHeap& h : data.conditions[c].heaps)
      d.measured.push_back(observe_heap(h.height_m, h.radii_m));
    for (const std::string& name : covariates) d.covariates.emplace_back(name, fields[c].at(name));
    in.conditions.push_back(std::move(d));
  }
  for (const PredictedHeap& p : predicted) {
    if (p.condition >= in.conditions.size()) throw stats::InputError("a prediction of an unknown condition");
    if (!p.heap) {
      ++missing[p.condition];
      continue;
    }
    in.conditions[p.condition].predicted.push_back(observe_heap(p.height_m, p.radii_m));
  }
  for (std::size_t c = 0; c < missing.size(); ++c) {
    if (missing[c] > 0) {
      in.notes.push_back("condition '" + in.conditions[c].name + "': " + std::to_string(missing[c]) +
                         " prediction run(s) made no heap and are left out");
    }
  }
  return in;
}

}  // namespace ballast::loop

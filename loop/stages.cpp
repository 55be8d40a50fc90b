#include "loop/stages.hpp"

#include <cmath>

#include "loop/report_json.hpp"

namespace ballast::loop {

using nlohmann::json;

std::vector<std::vector<std::array<std::vector<Observations>, 3>>> arrange_sensitivities(
    const SensitivityPlan& plan, std::size_t condition_count, const std::vector<PredictedTest>& tests) {
  std::vector<std::vector<std::array<std::vector<Observations>, 3>>> out(
      plan.knobs.size(), std::vector<std::array<std::vector<Observations>, 3>>(condition_count));
  for (std::size_t k = 0; k < tests.size() && k < plan.runs.size(); ++k) {
    if (!tests[k].made) continue;
    const SensitivityRun& run = plan.runs[k];
    out[run.knob][run.condition][run.level].push_back(tests[k].observed);
  }
  return out;
}

std::vector<PredictionRun> effect_runs(const std::vector<PredictionRun>& predictions, const Knob& knob,
                                       double value) {
  std::vector<PredictionRun> runs;
  for (const PredictionRun& r : predictions) {
    PredictionRun fresh = r;
    fresh.seed = r.seed + kEffectSeedOffset;
    fresh.config = with_knob(r.config, knob, value);
    fresh.config["seed"] = fresh.seed;
    runs.push_back(fresh);
  }
  return runs;
}

double rms_residual(const ResidualReport& report, Observable observable) {
  double sum = 0.0, n = 0.0;
  for (const Residual& r : report.residuals) {
    if (r.observable != observable) continue;
    sum += r.residual * r.residual;
    n += 1.0;
  }
  return std::sqrt(sum / n);
}

json effect_added_json(const ResidualReport& before, const LoopInput& after_input, const ResidualReport& after,
                       const Knob& knob, double value) {
  json rms = json::object();
  for (Observable o = 0; o < before.observables.size(); ++o) {
    rms[before.observables.names[o]] = {{"before", rms_residual(before, o)}, {"after", rms_residual(after, o)}};
  }
  json doc = report_json(after_input, after);
  doc["rms_residual"] = rms;
  doc["knob"] = {{"name", knob.name}, {"pointer", knob.pointer}, {"value", value}};
  if (knob.discrete()) doc["knob"]["alternative"] = knob.alternative;
  return doc;
}

}  // namespace ballast::loop

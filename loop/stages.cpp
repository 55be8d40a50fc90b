#include "loop/stages.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "loop/report_json.hpp"
#include "scene/lateral_config.hpp"
#include "scene/repose_config.hpp"
#include "stats/errors.hpp"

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

void check_sensitivity_configs(const SensitivityPlan& plan, const std::string& kind, const std::string& base_dir) {
  std::set<std::array<std::size_t, 3>> checked;  // (knob, level, condition): the seeds do not change a config's validity
  for (const SensitivityRun& run : plan.runs) {
    if (!checked.insert({run.knob, run.level, run.condition}).second) continue;
    const auto refuse = [&](const std::string& what) {
      std::ostringstream m;
      m << "knob " << plan.knobs[run.knob].name << " at " << plan.levels[run.knob][run.level] << " in condition "
        << run.condition + 1 << " makes a config the engine refuses: " << what;
      throw stats::InputError(m.str());
    };
    try {
      if (kind == "lateral") {
        (void)scene::parse_lateral_config(run.config, base_dir);
      } else {
        (void)scene::parse_repose_config(run.config, base_dir);
      }
    } catch (const std::exception& error) {  // a SceneFileError's what() names its field
      refuse(error.what());
    }
  }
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

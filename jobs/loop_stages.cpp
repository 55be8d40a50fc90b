// A loop job's stages (pipeline.hpp): the predictions, the candidates' sensitivities and the effect added,
// each planned by loop/ from the request and the runs made so far, so that the service's report is the one
// `ballast loop --json` writes for the same data, model, seeds and knobs.
#include <Eigen/Core>
#include <algorithm>
#include <map>

#include "jobs/errors.hpp"
#include "jobs/pipeline.hpp"
#include "loop/candidates.hpp"
#include "loop/comparison.hpp"
#include "loop/predictions.hpp"
#include "loop/report_json.hpp"
#include "loop/residuals.hpp"
#include "loop/seed_pairing.hpp"
#include "loop/stages.hpp"
#include "scene/measured_data.hpp"
#include "stats/errors.hpp"
#include "stats/term.hpp"

namespace ballast::jobs {

using nlohmann::json;

namespace {

// The loop as the request gives it: data set, model, seeds, alpha and knobs (the catalogue first, then the
// request's own, then the free parameters, as `ballast loop` orders them).
struct LoopSetup {
  scene::MeasuredDataSet data;
  json model;
  std::vector<std::uint64_t> seeds;
  double alpha = 0.05;
  std::vector<loop::Knob> knobs;
};

LoopSetup loop_setup(const JobRequest& r) {
  LoopSetup s;
  s.data = scene::parse_measured_data(r.full.at("data"), r.stl_dir.string());
  LoopModel model = loop_model(r);
  s.model = std::move(model.model);
  const int seeds = r.full.at("seeds").get<int>(), first = r.full.at("first_seed").get<int>();
  for (int k = 0; k < seeds; ++k) s.seeds.push_back(static_cast<std::uint64_t>(first + k));
  s.alpha = r.full.at("alpha").get<double>();
  std::vector<loop::Knob> own;
  for (const json& k : r.full.at("knobs")) own.push_back(loop::parse_knob(k.get<std::string>()));
  own.insert(own.end(), model.free.begin(), model.free.end());
  s.knobs = loop::loop_knobs(s.data, s.model, r.full.at("catalogue").get<bool>(),
                             r.full.value("model_candidates", false), own);
  return s;
}

// A run of the data set's kind: a repose config as it is, a lateral one in the envelope run_test reads.
RunPlan run_plan(const LoopSetup& s, const std::string& stage, const json& config, std::uint64_t seed,
                 const json& point) {
  const json input = s.data.kind == "lateral" ? json{{"lateral", config}} : config;
  return {stage, config.value("parameters", json::object()).dump(), static_cast<std::int64_t>(seed), input.dump(),
          point.dump()};
}

// What one finished run measured: a repose run's heap, or a lateral run's push read from its stored curve.
loop::PredictedTest run_test_result(const LoopSetup& s, std::size_t condition, const RunRow& run,
                                    const std::string& result_text) {
  loop::PredictedTest none{condition, false, {}};
  if (run.state != RunState::Succeeded || result_text.empty()) return none;
  const json result = json::parse(result_text);
  if (s.data.kind == "lateral") {
    const json& curve = result.at("curve");
    return loop::predicted_push(condition, s.data, curve.at("displacement").get<std::vector<double>>(),
                                curve.at("lateral_force").get<std::vector<double>>());
  }
  if (!run.heap) return none;
  return loop::predicted_heap(condition, true, result.at("apex_height").get<double>(),
                              result.at("base_radii").get<std::vector<double>>());
}

// What one stage's runs measured, in run order, each in the condition its point names.
std::vector<loop::PredictedTest> stage_tests(const LoopSetup& s, const std::string& stage,
                                             const std::vector<RunRow>& runs, const std::vector<std::string>& results) {
  std::vector<std::pair<std::int64_t, loop::PredictedTest>> indexed;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunRow& run = runs[k];
    if (run.stage != stage) continue;
    const auto condition = json::parse(run.point).at("condition").get<std::size_t>();
    indexed.emplace_back(run.index, run_test_result(s, condition, run, results[k]));
  }
  std::sort(indexed.begin(), indexed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<loop::PredictedTest> tests;
  for (auto& [index, test] : indexed) tests.push_back(std::move(test));
  return tests;
}

}  // namespace

namespace {

// The fitted surface's gradient at `parameters` by each factor's parameter, per unit of it (actual units),
// keyed by the free knob's pointer: d/dx of sum c_t prod x_i^p_i, term by term.
json surface_gradient(const SurfaceRow& surface, const std::vector<FactorSpec>& factors, const json& parameters) {
  const json coefficients = json::parse(surface.coefficients).at("actual");
  Eigen::VectorXd at = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(stats::kMaxFactors));
  for (const FactorSpec& f : factors) at[f.letter.at(0) - 'A'] = parameters.at(f.parameter).get<double>();
  json gradient = json::object();
  for (const FactorSpec& f : factors) {
    const auto factor = static_cast<std::size_t>(f.letter.at(0) - 'A');
    double g = 0.0;
    for (const auto& [term, c] : coefficients.items())
      g += c.at("estimate").get<double>() * stats::parse_term(term).derivative(at, factor);
    gradient["/parameters/" + f.parameter] = g;
  }
  return {{"response", surface.response}, {"gradient", gradient}, {"at", parameters}};
}

}  // namespace

LoopModel loop_model(const JobRequest& r) {
  LoopModel out;
  if (scene::measured_data_kind(r.full.at("data")) == "lateral") {
    // A lateral data set: the request's lateral fields, over the particles of its repose config (a
    // calibration's: its stones and their stiffness are the model's; its cylinder and floor are not).
    out.model = json::object();
    for (const char* shared : {"shape", "templates", "grading", "youngs_modulus", "rayleigh_fraction"}) {
      if (r.repose.contains(shared)) out.model[shared] = r.repose[shared];
    }
    out.model.merge_patch(r.lateral);
  } else {
    out.model = r.repose;
  }
  out.model["parameters"] = r.parameters;
  out.model.erase("seed");
  const json gradient = r.full.contains("free_surface") ? r.full["free_surface"].at("gradient") : json::object();
  for (const json& k : r.full.at("free")) {
    out.free.push_back(loop::parse_knob(k.get<std::string>()));
    loop::Knob& knob = out.free.back();
    knob.free = true;
    knob.moves = "a model parameter free to move with each candidate";
    if (gradient.contains(knob.pointer)) knob.surface_gradient = gradient[knob.pointer].get<double>();
  }
  return out;
}

JobRequest with_calibration_model(const JobRequest& loop_request, const std::optional<JobRow>& calibration,
                                  const std::optional<SurfaceRow>& surface) {
  const std::int64_t id = loop_request.full.at("calibration_job").get<std::int64_t>();
  const std::string job = "job " + std::to_string(id);
  if (!calibration) throw RequestError("/calibration_job", "there is no " + job);
  if (calibration->kind != JobKind::Calibration) {
    throw RequestError("/calibration_job", job + " is a " + kind_name(calibration->kind) + " job, not a calibration");
  }
  if (calibration->state != JobState::Succeeded) {
    throw RequestError("/calibration_job", job + " is " + state_name(calibration->state) +
                                               ": a loop starts from a finished calibration's optimum");
  }
  const json result = json::parse(calibration->result);
  const JobRequest fitted = stored_request(calibration->request);
  json doc = loop_request.full;
  doc.erase("calibration_job");
  doc["parameters"] = result.at("parameters");
  doc["repose"] = fitted.repose;
  json free = doc.value("free", json::array());
  for (const FactorSpec& f : fitted.factors) {
    const std::string pointer = "/parameters/" + f.parameter;
    bool given = false;
    for (const json& knob : free) given = given || knob.get<std::string>().rfind(pointer + "=", 0) == 0;
    if (!given) free.push_back(pointer + "=" + json(f.low).dump() + ":" + json(f.high).dump());
  }
  doc["free"] = free;
  if (surface) doc["free_surface"] = surface_gradient(*surface, fitted.factors, result.at("parameters"));
  doc["calibration"] = {{"job", id},
                        {"name", calibration->name},
                        {"parameters", result.at("parameters")},
                        {"optimum", result.value("optimum", json(nullptr))},
                        {"engine_version", calibration->engine_version}};
  return normalise_request(doc);
}

std::vector<RunPlan> loop_prediction_runs(const JobRequest& r) {
  const LoopSetup s = loop_setup(r);
  std::vector<RunPlan> runs;
  for (const loop::PredictionRun& p : loop::plan_predictions(s.data, s.model, s.seeds)) {
    runs.push_back(run_plan(s, "predictions", p.config, p.seed,
                            {{"condition", p.condition}, {"condition_name", s.data.conditions[p.condition].name}}));
  }
  return runs;
}

void check_loop_knobs(const JobRequest& r) {
  const LoopSetup s = loop_setup(r);
  if (s.knobs.empty()) return;
  try {
    loop::check_sensitivity_configs(loop::plan_sensitivities(loop::plan_predictions(s.data, s.model, s.seeds), s.knobs),
                                    s.data.kind, r.stl_dir.string());
  } catch (const stats::InputError& error) {
    throw RequestError("/knobs", error.what());
  }
}

std::int64_t loop_planned_run_count(const JobRequest& r) {
  const LoopSetup s = loop_setup(r);
  const std::vector<loop::PredictionRun> predictions = loop::plan_predictions(s.data, s.model, s.seeds);
  const std::size_t sensitivities = s.knobs.empty() ? 0 : loop::plan_sensitivities(predictions, s.knobs).runs.size();
  return static_cast<std::int64_t>(2 * predictions.size() + sensitivities);
}

LoopStep advance_loop(const JobRequest& r, const std::string& stage, const std::vector<RunRow>& runs,
                      const std::vector<std::string>& results) {
  // A run the engine stopped (a guard, a config it could not build) made no heap, as in `ballast loop`; one
  // that failed for another reason (Slurm gave up on it, it could not be sent) was never made, and the
  // loop's statistics cannot stand in for it.
  for (const RunRow& run : runs) {
    const bool engine = run.error.rfind("simulation stopped", 0) == 0 || run.error.rfind("scene:", 0) == 0 ||
                        run.error.rfind("repose config:", 0) == 0;
    if (run.stage == stage && run.state == RunState::Failed && !engine) {
      throw stats::InputError("run " + std::to_string(run.id) + " was not made: " + run.error);
    }
  }
  const LoopSetup s = loop_setup(r);
  const std::vector<loop::PredictionRun> predictions = loop::plan_predictions(s.data, s.model, s.seeds);
  const loop::LoopInput input = loop::loop_input(s.data, stage_tests(s, "predictions", runs, results));
  const loop::ResidualReport report = loop::analyse_residuals(input.conditions, s.alpha, 0.8, input.observables);
  LoopStep step;
  json comparison_doc, after_doc;
  const loop::SensitivityPlan plan =
      s.knobs.empty() ? loop::SensitivityPlan{} : loop::plan_sensitivities(predictions, s.knobs);
  if (stage == "predictions" && plan.runs.empty() && !s.knobs.empty()) {
    // Every knob was left out (each declared differently across the conditions): nothing to compare.
    comparison_doc = {{"candidates", json::array()}, {"named", nullptr}, {"notes", plan.notes},
                      {"verdict", "no candidate could be compared: every knob was left out (see the notes)"}};
  }
  if (stage == "predictions" && !plan.runs.empty()) {
    step.next_stage = "sensitivities";
    for (const loop::SensitivityRun& run : plan.runs) {
      step.runs.push_back(run_plan(s, "sensitivities", run.config, run.seed,
                                   {{"condition", run.condition}, {"knob", plan.knobs[run.knob].name},
                                    {"knob_index", run.knob}, {"level", run.level},
                                    {"value", plan.levels[run.knob][run.level]}}));
    }
    return step;
  }
  if (stage == "sensitivities" || stage == "effect") {
    const std::vector<loop::PredictedTest> tests = stage_tests(s, "sensitivities", runs, results);
    const loop::Comparison comparison = loop::compare_candidates(
        input.conditions, plan, loop::arrange_sensitivities(plan, s.data.conditions.size(), tests), s.alpha, 0.8,
        input.observables);
    comparison_doc = loop::comparison_json(comparison);
    comparison_doc["common_random_numbers"] =
        loop::seed_pairing_json(loop::seed_pairings(plan, tests, input.observables), plan, input);
    if (comparison.named) {
      const loop::CandidateResult& named = comparison.candidates[*comparison.named];
      const std::vector<loop::PredictionRun> fresh = loop::effect_runs(predictions, named.knob, loop::effect_value(named));
      if (stage == "sensitivities") {
        step.next_stage = "effect";
        for (const loop::PredictionRun& p : fresh) {
          step.runs.push_back(run_plan(s, "effect", p.config, p.seed,
                                       {{"condition", p.condition}, {"knob", named.knob.name}, {"value", loop::effect_value(named)}}));
        }
        return step;
      }
      const loop::LoopInput after_input = loop::loop_input(s.data, stage_tests(s, "effect", runs, results));
      const loop::ResidualReport after =
          loop::analyse_residuals(after_input.conditions, s.alpha, 0.8, after_input.observables);
      after_doc = loop::effect_added_json(report, after_input, after, named.knob, loop::effect_value(named));
    }
  }
  double wall_time = 0.0;
  for (const RunRow& run : runs) wall_time += run.wall_time.value_or(0.0);
  step.report = loop::report_json(input, report);
  step.report["comparison"] = comparison_doc;
  step.report["effect_added"] = after_doc;
  step.report["data_set"] = {{"source", s.data.source}, {"warnings", s.data.warnings}};
  step.report["model"] = s.model;
  step.report["seeds"] = s.seeds;
  step.report["cost"] = {{"runs", runs.size()}, {"run_wall_time", wall_time}};
  return step;
}

}  // namespace ballast::jobs

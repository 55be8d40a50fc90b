// `ballast loop`: a model checked against a measured data set (residuals, their noise and the tests of
// bias, trend and scatter), the candidate effects and the effect added.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <tuple>

#include "cli/commands.hpp"
#include "cli/local_runs.hpp"
#include "engine/simulation.hpp"
#include "jobs/errors.hpp"
#include "jobs/job_restore.hpp"
#include "jobs/pipeline.hpp"
#include "loop/candidates.hpp"
#include "loop/comparison.hpp"
#include "loop/predictions.hpp"
#include "loop/report_json.hpp"
#include "loop/residuals.hpp"
#include "loop/seed_pairing.hpp"
#include "loop/stages.hpp"
#include "scene/json_fields.hpp"
#include "scene/measured_data.hpp"
#include "stats/errors.hpp"

namespace ballast::cli {

using nlohmann::json;

namespace {

// How an observable is printed: a heap's angle in degrees and lengths in cm, a push's forces in N.
std::pair<double, const char*> display_unit(const loop::ObservableSet& set, loop::Observable o) {
  if (set.test == "lateral") return {1.0, "N"};
  return o == loop::kAngle ? std::pair{1.0, "deg"} : std::pair{100.0, "cm"};
}

void print_report(const loop::LoopInput& input, const loop::ResidualReport& report) {
  std::cout << std::fixed;
  std::cout << "residuals (measured - predicted), by condition:\n";
  for (const loop::Residual& r : report.residuals) {
    const auto [scale, unit] = display_unit(report.observables, r.observable);
    std::cout << "  " << std::left << std::setw(28) << input.conditions[r.condition].name << std::setw(20)
              << report.observables.names[r.observable] << std::right << std::setprecision(2) << std::setw(8)
              << r.residual * scale << " +- " << std::setw(5) << r.standard_error * scale << " " << unit
              << "  (lab " << r.measured_n << ", model " << r.predicted_n << ", p " << std::setprecision(3)
              << r.p << ")\n";
  }
  std::cout << "tests (Holm over " << report.tests.size() << ", alpha " << report.alpha << "):\n";
  for (const loop::ResidualTest& t : report.tests) {
    std::string name = t.kind + (t.covariate.empty() ? "" : " in " + t.covariate);
    std::cout << "  " << std::left << std::setw(30) << name << std::setw(20)
              << report.observables.names[t.observable] << std::right << std::setprecision(4) << "estimate "
              << std::setw(10) << t.estimate << "  p_holm " << std::setprecision(3) << t.p_holm
              << (t.beyond_noise ? "  BEYOND NOISE" : "");
    if (std::isfinite(t.detectable)) std::cout << "  detectable " << std::setprecision(4) << t.detectable;
    std::cout << "\n";
  }
  for (const std::string& n : input.notes) std::cout << "note: " << n << "\n";
  for (const std::string& n : report.notes) std::cout << "note: " << n << "\n";
  std::cout << (report.beyond_noise ? "verdict: the model misses something these data show\n"
                                    : "verdict: no residual beyond the noise of these data\n");
}

// Runs configs of the data set's kind and returns what each one measured; `condition[k]` is run k's.
std::vector<loop::PredictedTest> run_all(const scene::MeasuredDataSet& data, const std::vector<json>& configs,
                                         const std::vector<std::size_t>& condition, const std::string& base_dir,
                                         int jobs) {
  std::vector<loop::PredictedTest> out;
  if (data.kind == "lateral") {
    const std::vector<LocalPush> pushes = run_lateral_configs(configs, base_dir, jobs);
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      loop::PredictedTest t{condition[k], false, {}};
      if (pushes[k].pushed) {
        try {
          t = loop::predicted_push(condition[k], data, pushes[k].displacement_m, pushes[k].force_n);
        } catch (const stats::InputError& error) {
          throw SceneInputError("loop: run " + std::to_string(k + 1) + "'s curve: " + error.what());
        }
      }
      out.push_back(std::move(t));
    }
    return out;
  }
  const std::vector<LocalHeap> heaps = run_repose_configs(configs, base_dir, jobs);
  for (std::size_t k = 0; k < heaps.size(); ++k)
    out.push_back(loop::predicted_heap(condition[k], heaps[k].heap, heaps[k].height_m, heaps[k].radii_m));
  return out;
}

}  // namespace

namespace {

struct LoopOptions {
  std::optional<std::string> data_path, model_text, json_path, calibration_dir;
  std::vector<std::string> free_specs;  // as given, for a calibration's model to add its factors to
  int seeds = 6, first_seed = 1, jobs = default_jobs();
  double alpha = 0.05;
  bool catalogue = true, model_candidates = false;
  std::vector<loop::Knob> knobs;  // --knob and --free, in the order given
};

loop::Knob knob_option(const std::string& option, const std::string& text) {
  try {
    return loop::parse_knob(text);
  } catch (const stats::InputError& error) {
    throw UsageError("loop: " + option + ": " + error.what());
  }
}

LoopOptions parse_loop_options(const std::vector<std::string>& args) {
  LoopOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 == args.size()) throw UsageError("loop: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--model") {
      o.model_text = value();
    } else if (a == "--seeds") {
      o.seeds = parse_whole("--seeds", value(), 2, 1000000);
    } else if (a == "--first-seed") {
      o.first_seed = parse_whole("--first-seed", value(), 0, 1000000);
    } else if (a == "--jobs") {
      o.jobs = parse_whole("--jobs", value(), 1, 1000000);
    } else if (a == "--alpha") {
      o.alpha = parse_number("--alpha", value());
    } else if (a == "--json") {
      o.json_path = value();
    } else if (a == "--knob") {
      o.knobs.push_back(knob_option(a, value()));
    } else if (a == "--calibration") {
      o.calibration_dir = value();
    } else if (a == "--free") {
      o.free_specs.push_back(value());
      o.knobs.push_back(knob_option(a, o.free_specs.back()));
      o.knobs.back().free = true;
      o.knobs.back().moves = "a model parameter free to move with each candidate";
    } else if (a == "--no-catalogue") {
      o.catalogue = false;
    } else if (a == "--model-candidates") {
      o.model_candidates = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("loop: unknown option '" + a + "'");
    } else if (o.data_path) {
      throw UsageError("loop takes one data set");
    } else {
      o.data_path = a;
    }
  }
  if (!o.data_path) throw UsageError("loop needs a measured data set (schemas/measured_data.schema.json)");
  if (o.model_text && o.calibration_dir) throw UsageError("loop: give --model or --calibration, not both");
  return o;
}

// The data set, its warnings printed, every measured test readable as the loop reads it, before any run.
scene::MeasuredDataSet read_data_set(const std::string& path) {
  try {
    scene::MeasuredDataSet data = scene::read_measured_data(path);
    for (const std::string& w : data.warnings) std::cerr << "warning: " << w << "\n";
    (void)loop::loop_input(data, {});
    return data;
  } catch (const scene::SceneFileError& error) {
    throw SceneInputError("data set " + path + ": " + error.what());
  }
}

// The model: --model's fields, or a calibration's as the service resolves a loop on a calibration job (its
// optimum and repose config, its factors free and tied by its fitted surface; they replace the --free
// knobs in `knobs`). `calibration_record` says where it came from.
json resolve_model(const LoopOptions& o, std::vector<loop::Knob>& knobs, json& calibration_record) {
  if (!o.calibration_dir) return o.model_text ? json_argument(*o.model_text, "--model") : json::object();
  std::ifstream in(*o.data_path);
  json request = {{"kind", "loop"}, {"data", json::parse(in)}, {"free", o.free_specs}};
  jobs::JobRequest resolved;
  try {
    const jobs::RestoredJob exported = jobs::read_export(*o.calibration_dir);
    request["calibration_job"] = exported.job.id;
    resolved = jobs::with_calibration_model(jobs::normalise_request(request), exported.job, exported.surface);
  } catch (const std::runtime_error& error) {
    throw SceneInputError("loop: --calibration " + *o.calibration_dir + ": " + error.what());
  }
  jobs::LoopModel model = jobs::loop_model(resolved);
  std::erase_if(knobs, [](const loop::Knob& k) { return k.free; });
  knobs.insert(knobs.end(), model.free.begin(), model.free.end());
  calibration_record = resolved.full.at("calibration");
  if (resolved.full.contains("free_surface")) calibration_record["free_surface"] = resolved.full["free_surface"];
  return std::move(model.model);
}

// The runs of one stage of a loop, made here: each config of the data set's kind on the options' threads.
struct LocalStage {
  const scene::MeasuredDataSet& data;
  std::string base_dir;
  int jobs = 1;
  std::size_t runs = 0;  // made so far, over every stage

  std::vector<loop::PredictedTest> run(const std::vector<json>& configs, const std::vector<std::size_t>& condition) {
    runs += configs.size();
    return run_all(data, configs, condition, base_dir, jobs);
  }
};

template <class Run>
void configs_of(const std::vector<Run>& runs, std::vector<json>& configs, std::vector<std::size_t>& condition) {
  for (const Run& r : runs) {
    configs.push_back(r.config);
    condition.push_back(r.condition);
  }
}

void print_candidates(const loop::LoopInput& input, const loop::Comparison& comparison, const json& shared_seeds) {
  std::cout << "candidates (" << input.observables.independent_name << " of every condition; Holm over "
            << comparison.candidates.size() << "):\n";
  for (const loop::CandidateResult& c : comparison.candidates) {
    std::cout << "  " << std::left << std::setw(20) << c.knob.name << std::right << std::setprecision(3)
              << " declared " << std::setw(7) << c.declared << "  best " << std::setw(7) << c.best << " ["
              << c.interval_low << ", " << c.interval_high << "]  evidence " << std::setw(7) << c.evidence
              << "  p_holm " << c.p_holm << "  detectable change " << c.detectable_change << "  held-out chi2 "
              << c.held_out_before << " -> " << c.held_out_after << "\n";
  }
  for (const std::string& n : comparison.notes) std::cout << "note: " << n << "\n";
  std::cout << comparison.verdict << "\n";
  std::cout << "shared seeds leave of a sensitivity's variance (mean over knobs and conditions):";
  for (const auto& [name, ratio] : shared_seeds.at("mean_variance_ratio").items()) {
    std::cout << " " << name << " " << (ratio.is_number() ? std::to_string(ratio.get<double>()) : "-");
  }
  std::cout << "\n";
}

// The effect added: the named knob at its fitted value with fresh seeds, and the error before and after.
json effect_stage(LocalStage& stage, const std::vector<loop::PredictionRun>& predictions,
                  const loop::ResidualReport& report, const loop::CandidateResult& named, double alpha) {
  std::vector<json> fresh;
  std::vector<std::size_t> condition;
  configs_of(loop::effect_runs(predictions, named.knob, loop::effect_value(named)), fresh, condition);
  const loop::LoopInput after_input = loop::loop_input(stage.data, stage.run(fresh, condition));
  const loop::ResidualReport after =
      loop::analyse_residuals(after_input.conditions, alpha, 0.8, after_input.observables);
  std::cout << "with " << named.knob.name << " = " << loop::effect_value(named) << " (fresh seeds):\n";
  for (loop::Observable o = 0; o < report.observables.size(); ++o) {
    std::cout << "  rms residual of " << report.observables.names[o] << ": " << std::setprecision(4)
              << loop::rms_residual(report, o) << " -> " << loop::rms_residual(after, o) << "\n";
  }
  std::cout << (after.beyond_noise ? "  something is still beyond the noise\n"
                                   : "  the residuals are now within the noise\n");
  return loop::effect_added_json(report, after_input, after, named.knob, loop::effect_value(named));
}

// The candidates, each knob at two more values in every condition with the same seeds, and the effect
// added when one is named: the report's `comparison` and `effect_added`.
std::pair<json, json> candidate_stages(LocalStage& stage, const std::vector<loop::PredictionRun>& predictions,
                                       const loop::LoopInput& input, const loop::ResidualReport& report,
                                       const std::vector<loop::Knob>& knobs, double alpha) {
  loop::SensitivityPlan plan;
  loop::Comparison comparison;
  std::vector<loop::PredictedTest> tests;
  try {
    plan = loop::plan_sensitivities(predictions, knobs);
    std::cerr << "loop: " << plan.knobs.size() << " knob(s), free parameters included, " << plan.runs.size()
              << " sensitivity runs\n";
    std::vector<json> configs;
    std::vector<std::size_t> condition;
    configs_of(plan.runs, configs, condition);
    tests = stage.run(configs, condition);
    comparison = loop::compare_candidates(input.conditions, plan,
                                          loop::arrange_sensitivities(plan, stage.data.conditions.size(), tests),
                                          alpha, 0.8, input.observables);
  } catch (const stats::InputError& error) {
    throw SceneInputError(std::string("loop: ") + error.what());
  }
  json comparison_doc = loop::comparison_json(comparison);
  comparison_doc["common_random_numbers"] =
      loop::seed_pairing_json(loop::seed_pairings(plan, tests, input.observables), plan, input);
  print_candidates(input, comparison, comparison_doc["common_random_numbers"]);
  json after_doc;
  if (comparison.named) {
    after_doc = effect_stage(stage, predictions, report, comparison.candidates[*comparison.named], alpha);
  }
  return {comparison_doc, after_doc};
}

}  // namespace

int loop_command(const std::vector<std::string>& args) {
  const LoopOptions o = parse_loop_options(args);
  const scene::MeasuredDataSet data = read_data_set(*o.data_path);
  std::vector<loop::Knob> knobs = o.knobs;
  json calibration_record;
  const json model = resolve_model(o, knobs, calibration_record);
  std::vector<std::uint64_t> seed_list;
  for (int k = 0; k < o.seeds; ++k) seed_list.push_back(static_cast<std::uint64_t>(o.first_seed + k));

  const auto start = std::chrono::steady_clock::now();
  const std::vector<loop::PredictionRun> predictions = loop::plan_predictions(data, model, seed_list);
  // The candidates: the catalogue's, the model's own if asked, then the user's and the free parameters; every
  // config they will run is built now, so that a knob the engine refuses stops the loop before any run.
  knobs = loop::loop_knobs(data, model, o.catalogue, o.model_candidates, knobs);
  const std::string base_dir = std::filesystem::path(*o.data_path).parent_path().string();
  try {
    if (!knobs.empty())
      loop::check_sensitivity_configs(loop::plan_sensitivities(predictions, knobs), data.kind, base_dir);
  } catch (const stats::InputError& error) {
    throw SceneInputError(std::string("loop: ") + error.what());
  }
  std::cerr << "loop: " << data.conditions.size() << " condition(s) x " << o.seeds << " seeds = "
            << predictions.size() << " runs on " << o.jobs << " thread(s)\n";
  LocalStage stage{data, base_dir, o.jobs};
  std::vector<json> configs;
  std::vector<std::size_t> condition;
  configs_of(predictions, configs, condition);
  const loop::LoopInput input = loop::loop_input(data, stage.run(configs, condition));
  loop::ResidualReport report;
  try {
    report = loop::analyse_residuals(input.conditions, o.alpha, 0.8, input.observables);
  } catch (const stats::InputError& error) {
    throw SceneInputError(std::string("loop: ") + error.what());
  }
  print_report(input, report);

  json comparison_doc, after_doc;
  if (!knobs.empty()) {
    std::tie(comparison_doc, after_doc) = candidate_stages(stage, predictions, input, report, knobs, o.alpha);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "cost: " << stage.runs << " DEM runs, " << std::setprecision(1) << wall << " s of wall time\n";
  if (o.json_path) {
    json doc = loop::report_json(input, report);
    doc["comparison"] = comparison_doc;
    doc["effect_added"] = after_doc;
    doc["data_set"] = {{"path", *o.data_path}, {"source", data.source}, {"warnings", data.warnings}};
    doc["model"] = model;
    if (!calibration_record.is_null()) doc["calibration"] = calibration_record;
    doc["seeds"] = seed_list;
    doc["cost"] = {{"runs", stage.runs}, {"wall_time", wall}};
    doc["engine_version"] = engine::engine_version();
    write_json(*o.json_path, doc);
  }
  return kExitOk;
}

}  // namespace ballast::cli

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

int loop_command(const std::vector<std::string>& args) {
  std::optional<std::string> data_path, model_text, json_path, calibration_dir;
  std::vector<std::string> free_specs;  // as given, for a calibration's model to add its factors to
  int seeds = 6, first_seed = 1, jobs = default_jobs();
  double alpha = 0.05;
  bool catalogue = true;
  std::vector<loop::Knob> knobs;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 == args.size()) throw UsageError("loop: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--model") {
      model_text = value();
    } else if (a == "--seeds") {
      seeds = parse_whole("--seeds", value(), 2, 1000000);
    } else if (a == "--first-seed") {
      first_seed = parse_whole("--first-seed", value(), 0, 1000000);
    } else if (a == "--jobs") {
      jobs = parse_whole("--jobs", value(), 1, 1000000);
    } else if (a == "--alpha") {
      alpha = parse_number("--alpha", value());
    } else if (a == "--json") {
      json_path = value();
    } else if (a == "--knob") {
      try {
        knobs.push_back(loop::parse_knob(value()));
      } catch (const stats::InputError& error) {
        throw UsageError(std::string("loop: --knob: ") + error.what());
      }
    } else if (a == "--calibration") {
      calibration_dir = value();
    } else if (a == "--free") {
      free_specs.push_back(value());
      try {
        knobs.push_back(loop::parse_knob(free_specs.back()));
      } catch (const stats::InputError& error) {
        throw UsageError(std::string("loop: --free: ") + error.what());
      }
      knobs.back().free = true;
      knobs.back().moves = "a model parameter free to move with each candidate";
    } else if (a == "--no-catalogue") {
      catalogue = false;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("loop: unknown option '" + a + "'");
    } else if (data_path) {
      throw UsageError("loop takes one data set");
    } else {
      data_path = a;
    }
  }
  if (!data_path) throw UsageError("loop needs a measured data set (schemas/measured_data.schema.json)");
  scene::MeasuredDataSet data;
  try {
    data = scene::read_measured_data(*data_path);
  } catch (const scene::SceneFileError& error) {
    throw SceneInputError("data set " + *data_path + ": " + error.what());
  }
  for (const std::string& w : data.warnings) std::cerr << "warning: " << w << "\n";
  try {
    (void)loop::loop_input(data, {});  // every measured test readable as the loop reads it, before any run
  } catch (const scene::SceneFileError& error) {
    throw SceneInputError("data set " + *data_path + ": " + error.what());
  }
  json model = model_text ? json_argument(*model_text, "--model") : json::object();
  json calibration_record;
  if (calibration_dir) {
    if (model_text) throw UsageError("loop: give --model or --calibration, not both");
    // The service's own resolution of a loop on a calibration job, on the calibration's export: its optimum
    // and repose config, its factors free, tied by its fitted surface.
    std::ifstream in(*data_path);
    json request = {{"kind", "loop"}, {"data", json::parse(in)}, {"free", free_specs}};
    jobs::JobRequest resolved;
    try {
      const jobs::RestoredJob exported = jobs::read_export(*calibration_dir);
      request["calibration_job"] = exported.job.id;
      resolved = jobs::with_calibration_model(jobs::normalise_request(request), exported.job, exported.surface);
    } catch (const std::runtime_error& error) {
      throw SceneInputError("loop: --calibration " + *calibration_dir + ": " + error.what());
    }
    jobs::LoopModel resolved_model = jobs::loop_model(resolved);
    model = std::move(resolved_model.model);
    std::erase_if(knobs, [](const loop::Knob& k) { return k.free; });
    knobs.insert(knobs.end(), resolved_model.free.begin(), resolved_model.free.end());
    calibration_record = resolved.full.at("calibration");
    if (resolved.full.contains("free_surface")) calibration_record["free_surface"] = resolved.full["free_surface"];
  }
  std::vector<std::uint64_t> seed_list;
  for (int k = 0; k < seeds; ++k) seed_list.push_back(static_cast<std::uint64_t>(first_seed + k));

  const auto start = std::chrono::steady_clock::now();
  const std::vector<loop::PredictionRun> runs = loop::plan_predictions(data, model, seed_list);
  std::vector<json> configs;
  for (const loop::PredictionRun& r : runs) configs.push_back(r.config);
  std::cerr << "loop: " << data.conditions.size() << " condition(s) x " << seeds << " seeds = " << runs.size()
            << " runs on " << jobs << " thread(s)\n";
  const std::string base_dir = std::filesystem::path(*data_path).parent_path().string();
  std::vector<std::size_t> run_condition;
  for (const loop::PredictionRun& r : runs) run_condition.push_back(r.condition);
  const loop::LoopInput input = loop::loop_input(data, run_all(data, configs, run_condition, base_dir, jobs));
  std::size_t run_count = runs.size();
  loop::ResidualReport report;
  try {
    report = loop::analyse_residuals(input.conditions, alpha, 0.8, input.observables);
  } catch (const stats::InputError& error) {
    throw SceneInputError(std::string("loop: ") + error.what());
  }
  print_report(input, report);

  // The candidates: each knob at two more values in every condition, with the same seeds.
  if (catalogue) {
    std::vector<loop::Knob> all = loop::catalogue_of(data.kind);
    all.insert(all.end(), knobs.begin(), knobs.end());
    knobs = all;
  }
  json comparison_doc, after_doc;
  if (!knobs.empty()) {
    loop::SensitivityPlan plan;
    try {
      plan = loop::plan_sensitivities(runs, knobs);
    } catch (const stats::InputError& error) {
      throw SceneInputError(std::string("loop: ") + error.what());
    }
    std::cerr << "loop: " << plan.knobs.size() << " knob(s), free parameters included, " << plan.runs.size()
              << " sensitivity runs\n";
    std::vector<json> sensitivity_configs;
    std::vector<std::size_t> sensitivity_condition;
    for (const loop::SensitivityRun& r : plan.runs) {
      sensitivity_configs.push_back(r.config);
      sensitivity_condition.push_back(r.condition);
    }
    const std::vector<loop::PredictedTest> tests =
        run_all(data, sensitivity_configs, sensitivity_condition, base_dir, jobs);
    run_count += tests.size();
    const auto sensitivities = loop::arrange_sensitivities(plan, data.conditions.size(), tests);
    loop::Comparison comparison;
    try {
      comparison = loop::compare_candidates(input.conditions, plan, sensitivities, alpha, 0.8, input.observables);
    } catch (const stats::InputError& error) {
      throw SceneInputError(std::string("loop: ") + error.what());
    }
    std::cout << "candidates (" << input.observables.independent_name << " of every condition; Holm over "
              << comparison.candidates.size()
              << "):\n";
    for (const loop::CandidateResult& c : comparison.candidates) {
      std::cout << "  " << std::left << std::setw(20) << c.knob.name << std::right << std::setprecision(3)
                << " declared " << std::setw(7) << c.declared << "  best " << std::setw(7) << c.best << " ["
                << c.interval_low << ", " << c.interval_high << "]  evidence " << std::setw(7) << c.evidence
                << "  p_holm " << c.p_holm << "  detectable change " << c.detectable_change
                << "  held-out chi2 " << c.held_out_before << " -> " << c.held_out_after << "\n";
    }
    for (const std::string& n : comparison.notes) std::cout << "note: " << n << "\n";
    std::cout << comparison.verdict << "\n";
    comparison_doc = loop::comparison_json(comparison);
    comparison_doc["common_random_numbers"] =
        loop::seed_pairing_json(loop::seed_pairings(plan, tests, input.observables), plan, input);
    std::cout << "shared seeds leave of a sensitivity's variance (mean over knobs and conditions):";
    for (const auto& [name, ratio] : comparison_doc["common_random_numbers"]["mean_variance_ratio"].items()) {
      std::cout << " " << name << " " << (ratio.is_number() ? std::to_string(ratio.get<double>()) : "-");
    }
    std::cout << "\n";

    // The effect added: the named knob at its fitted value, fresh seeds, and the error before and after.
    if (comparison.named) {
      const loop::CandidateResult& named = comparison.candidates[*comparison.named];
      std::vector<json> fresh;
      for (const loop::PredictionRun& r : loop::effect_runs(runs, named.knob, named.best)) fresh.push_back(r.config);
      const loop::LoopInput after_input =
          loop::loop_input(data, run_all(data, fresh, run_condition, base_dir, jobs));
      run_count += fresh.size();
      const loop::ResidualReport after =
          loop::analyse_residuals(after_input.conditions, alpha, 0.8, after_input.observables);
      std::cout << "with " << named.knob.name << " = " << named.best << " (fresh seeds):\n";
      for (loop::Observable o = 0; o < report.observables.size(); ++o) {
        std::cout << "  rms residual of " << report.observables.names[o] << ": " << std::setprecision(4)
                  << loop::rms_residual(report, o) << " -> " << loop::rms_residual(after, o) << "\n";
      }
      std::cout << (after.beyond_noise ? "  something is still beyond the noise\n"
                                       : "  the residuals are now within the noise\n");
      after_doc = loop::effect_added_json(report, after_input, after, named.knob, named.best);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "cost: " << run_count << " DEM runs, " << std::setprecision(1) << wall << " s of wall time\n";
  if (json_path) {
    json doc = loop::report_json(input, report);
    doc["comparison"] = comparison_doc;
    doc["effect_added"] = after_doc;

    doc["data_set"] = {{"path", *data_path}, {"source", data.source}, {"warnings", data.warnings}};
    doc["model"] = model;
    if (!calibration_record.is_null()) doc["calibration"] = calibration_record;
    doc["seeds"] = seed_list;
    doc["cost"] = {{"runs", run_count}, {"wall_time", wall}};
    doc["engine_version"] = engine::engine_version();
    write_json(*json_path, doc);
  }
  return kExitOk;
}

}  // namespace ballast::cli

#include "jobs/lateral_runner.hpp"

#include <algorithm>
#include <optional>

#include "engine/errors.hpp"
#include "engine/lateral_test.hpp"
#include "jobs/data_folder.hpp"
#include "jobs/errors.hpp"
#include "loop/lateral_rounds.hpp"
#include "scene/json_fields.hpp"
#include "scene/lateral_config.hpp"
#include "scene/lateral_result_writer.hpp"
#include "scene/measured_data.hpp"
#include "scene/repose_config.hpp"
#include "scene/sha256.hpp"

namespace ballast::jobs {

using nlohmann::json;

namespace {

RunOutcome failed(const std::string& error) {
  RunOutcome outcome;
  outcome.state = RunState::Failed;
  outcome.error = error;
  return outcome;
}

// Where the run is, as a rising fraction: the preparation's phases share the first 30%, the push the rest.
RunProgress lateral_progress(engine::LateralPhase phase, const engine::Simulation& sim, double pushed_by,
                             double push_distance) {
  RunProgress p{engine::phase_name(phase), sim.time(), 0.0};
  const double preparation = 0.3;
  switch (phase) {
    case engine::LateralPhase::Fill: p.fraction = 0.0; break;
    case engine::LateralPhase::Lower: p.fraction = 0.1 * preparation; break;
    case engine::LateralPhase::Crib: p.fraction = 0.3 * preparation; break;
    case engine::LateralPhase::Settle: p.fraction = 0.8 * preparation; break;
    case engine::LateralPhase::Push:
      p.fraction = preparation + (1.0 - preparation) * std::clamp(pushed_by / push_distance, 0.0, 1.0);
      break;
  }
  return p;
}

}  // namespace

RunOutcome run_lateral(const json& config, const json& measured, const std::filesystem::path& data_dir,
                       std::int64_t run_id,
                       const std::atomic<bool>* stop, const std::function<void(const RunProgress&)>& progress,
                       const ReposeRunSettings& settings) {
  const std::filesystem::path stl_dir = stl_folder(data_dir);
  const std::filesystem::path run_dir = run_folder(data_dir, run_id);
  // The written config names its STL files from the run's own folder, as run_repose's does.
  json written = config;
  std::string bytes;
  scene::LateralConfig parsed;
  std::optional<scene::MeasuredRounds> rounds;
  try {
    check_files_in(config, stl_dir, "");
    for (const scene::NamedFile& file : scene::repose_config_files(config)) {
      written[json::json_pointer(file.pointer)] = (std::filesystem::path("../..") / "stl" / file.name).string();
    }
    bytes = written.dump(2);
    parsed = scene::parse_lateral_config(config, stl_dir.string());
    if (!measured.is_null()) rounds = scene::parse_measured_rounds(measured, stl_dir.string());
  } catch (const RequestError& error) {
    return failed(std::string("lateral config: ") + error.what());
  } catch (const scene::SceneFileError& error) {
    return failed(std::string("lateral config: ") + error.what());
  }
  if (stop && *stop) throw engine::RunCancelled("the run was cancelled before it started");
  engine::LateralTest& test = parsed.test;
  test.stop = stop;
  if (settings.max_threads > 0) test.threads = std::min(test.threads, settings.max_threads);
  const std::string sha = scene::sha256_hex(bytes);
  if (settings.checkpoint_interval >= 0.0) {
    make_run_folder(run_dir);
    test.checkpoint_file = (run_dir / "checkpoint.bin").string();
    test.checkpoint_interval = settings.checkpoint_interval;
    test.checkpoint_key = sha;
  }
  const std::size_t pushed = engine::lateral_sleeper_wall(test, test.bed.sleepers / 2);
  double origin = 0.0;
  engine::LateralPhase last = engine::LateralPhase::Fill;
  const auto report = [&](engine::LateralPhase phase, const engine::Simulation& sim) {
    if (phase != last && phase == engine::LateralPhase::Push) origin = sim.wall_displacement(pushed).x();
    last = phase;
    if (progress) progress(lateral_progress(phase, sim, sim.wall_displacement(pushed).x() - origin, test.push.distance));
  };
  engine::LateralResult result;
  try {
    result = engine::run_lateral_test(test, report);
  } catch (const engine::SimulationError& error) {
    discard_checkpoint(data_dir, run_id);
    return failed(std::string("simulation stopped: ") + error.what());
  } catch (const engine::SceneError& error) {
    discard_checkpoint(data_dir, run_id);
    return failed(std::string("scene: ") + error.what());
  }
  json compared;
  if (rounds) compared = loop::rounds_json(*rounds, loop::compare_rounds(result, *rounds, config));
  write_into_run_folder(run_dir, [&] {
    scene::write_lateral_result(run_dir.string(), result, parsed, bytes, sha, compared);
  });
  json stored = scene::lateral_result_to_json(result, parsed, sha);
  if (rounds) stored["measured"] = std::move(compared);
  stored["result_folder"] = run_folder_name(run_id);
  RunOutcome outcome;
  outcome.state = RunState::Succeeded;
  outcome.wall_time = result.wall_time;
  outcome.result = stored.dump();
  return outcome;
}

json lateral_job_result(const RunRow& run, const std::string& run_result) {
  const json r = json::parse(run_result);
  json out = {{"run_id", run.id}, {"parameters", json::parse(run.parameters)}, {"seed", run.seed}};
  for (const char* key : {"resistance", "plateau", "share", "acceptance", "result_folder"}) out[key] = r.at(key);
  if (r.contains("measured")) out["measured"] = r.at("measured");
  const json& bed = r.at("bed");
  out["bed"] = {{"cell", bed.at("cell")}, {"clump_count", bed.at("clump_count")},
                {"bulk_density", bed.at("bulk_density")}};
  return out;
}

RunOutcome run_test(const json& input, const std::filesystem::path& data_dir, std::int64_t run_id,
                    const std::atomic<bool>* stop, const std::function<void(const RunProgress&)>& progress,
                    const ReposeRunSettings& settings) {
  const auto failed = [](const std::string& reason) {
    RunOutcome outcome;
    outcome.state = RunState::Failed;
    outcome.error = reason;
    return outcome;
  };
  try {
    // A repose config has no "lateral" field (its schema allows none), so the envelope cannot be mistaken.
    if (input.is_object() && input.contains("lateral") &&
        input.size() == (input.contains("measured") ? 2u : 1u)) {
      return run_lateral(input.at("lateral"), input.value("measured", json()), data_dir, run_id, stop, progress,
                         settings);
    }
    return run_repose(input, data_dir, run_id, stop, progress, settings);
  } catch (const engine::RunCancelled&) {
    throw;
  } catch (const RunFolderError& error) {
    return failed(error.what());
  } catch (const std::exception& error) {
    return failed(std::string("the run stopped on an unexpected error: ") + error.what());
  }
}

}  // namespace ballast::jobs

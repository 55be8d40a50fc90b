#include "jobs/repose_runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/errors.hpp"
#include "engine/repose_test.hpp"
#include "jobs/data_folder.hpp"
#include "jobs/errors.hpp"
#include "scene/json_fields.hpp"
#include "scene/repose_config.hpp"
#include "scene/repose_result_writer.hpp"
#include "scene/sha256.hpp"

namespace ballast::jobs {

using nlohmann::json;

void discard_checkpoint(const std::filesystem::path& data_dir, std::int64_t run_id) {
  std::error_code ignored;
  std::filesystem::remove(run_folder(data_dir, run_id) / "checkpoint.bin", ignored);
}

RunOutcome run_repose(const json& config, const std::filesystem::path& data_dir, std::int64_t run_id,
                      const std::atomic<bool>* stop,
                      const std::function<void(const RunProgress&)>& progress, const ReposeRunSettings& settings) {
  RunOutcome outcome;
  const std::filesystem::path stl_dir = stl_folder(data_dir);
  const std::filesystem::path run_dir = run_folder(data_dir, run_id);
  // The config the run writes names its STL stones from its own folder (DATA/runs/ID/../../stl/NAME), as
  // `ballast repose` reads a config: the run folder's config.json makes the same run again anywhere the data
  // folder is, a compute node of the Slurm executor or a user's `ballast repose DATA/runs/ID/config.json`.
  nlohmann::json written = config;
  std::string bytes;
  scene::ReposeConfig parsed;
  try {
    check_files_in(config, stl_dir, "");
    for (const scene::NamedFile& file : scene::repose_config_files(config)) {
      written[nlohmann::json::json_pointer(file.pointer)] = (std::filesystem::path("../..") / "stl" / file.name).string();
    }
    bytes = written.dump(2);
    // The same files read from DATA/stl (the run folder need not exist yet for "../.." to pass through).
    parsed = scene::parse_repose_config(config, stl_dir.string());
  } catch (const RequestError& error) {
    outcome.state = RunState::Failed;
    outcome.error = std::string("repose config: ") + error.what();
    return outcome;
  } catch (const scene::SceneFileError& error) {
    outcome.state = RunState::Failed;
    outcome.error = std::string("repose config: ") + error.what();
    return outcome;
  }
  // Filling an STL stone can take a while: a cancel in the meantime need not wait for the first step.
  if (stop && *stop) throw engine::RunCancelled("the run was cancelled before it started");
  parsed.test.stop = stop;
  if (settings.max_threads > 0) parsed.test.threads = std::min(parsed.test.threads, settings.max_threads);
  const std::string sha = scene::sha256_hex(bytes);
  if (settings.checkpoint_interval >= 0.0) {
    make_run_folder(run_dir);
    parsed.test.checkpoint_file = (run_dir / "checkpoint.bin").string();
    parsed.test.checkpoint_interval = settings.checkpoint_interval;
    parsed.test.checkpoint_key = sha;
  }
  const double lift_duration = parsed.test.cylinder_height / parsed.test.lift_speed;
  const double settle = parsed.test.max_settle_time;
  double lift_start = -1.0;
  const auto report = [&](engine::ReposePhase phase, const engine::Simulation& sim) {
    if (!progress) return;
    const double t = sim.time();
    if (phase != engine::ReposePhase::Fill && lift_start < 0.0) lift_start = t;
    const double expected = (lift_start < 0.0 ? t : lift_start) + lift_duration + settle;
    progress({engine::phase_name(phase), t, std::clamp(t / expected, 0.0, 1.0)});
  };
  engine::ReposeResult result;
  try {
    result = engine::run_repose_test(parsed.test, report);
  } catch (const engine::SimulationError& error) {
    discard_checkpoint(data_dir, run_id);  // a failed run is final: nothing will resume it
    outcome.state = RunState::Failed;
    outcome.error = std::string("simulation stopped: ") + error.what();
    return outcome;
  } catch (const engine::SceneError& error) {
    discard_checkpoint(data_dir, run_id);
    outcome.state = RunState::Failed;
    outcome.error = std::string("scene: ") + error.what();
    return outcome;
  }
  write_into_run_folder(run_dir,
                        [&] { scene::write_repose_result(run_dir.string(), result, parsed, bytes, sha); });
  json stored = scene::repose_result_to_json(result, parsed, sha);
  // The particles (megabytes for a full-size heap) stay in the result folder; the row keeps the rest.
  stored.erase("particles");
  // Relative to the data folder, so that the database and the data folder can move together.
  stored["result_folder"] = run_folder_name(run_id);
  const engine::HeapMeasurement& h = result.heap;
  outcome.state = RunState::Succeeded;
  outcome.wall_time = result.wall_time;
  outcome.heap = h.heap;
  if (h.heap && std::isfinite(h.angle_of_repose_deg)) outcome.angle_deg = h.angle_of_repose_deg;
  if (h.heap && std::isfinite(h.slope_fit_angle_deg)) outcome.slope_fit_angle_deg = h.slope_fit_angle_deg;
  outcome.apex_height = h.apex_height;
  outcome.base_radii = h.base_radii;
  outcome.direction_angles_deg = h.direction_angles_deg;
  for (double a : h.slope_fit_angles_deg) {
    outcome.slope_fit_angles_deg.push_back(h.heap && std::isfinite(a) ? std::optional<double>(a) : std::nullopt);
  }
  outcome.result = stored.dump();
  return outcome;
}

}  // namespace ballast::jobs

#pragma once
/// One DEM repose run of a job: the config in, the measured heap out, the full result folder written under
/// the data folder. Progress goes to a callback as an estimated fraction of the run's simulated time.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "jobs/store.hpp"

namespace ballast::jobs {

/// Where a running run is.
struct RunProgress {
  std::string phase;            ///< "fill", "lift" or "settle"
  double simulated_time = 0.0;  ///< s
  /// Simulated time over an upper estimate of the run's whole simulated time (the fill so far, the lift,
  /// cylinder_height / lift_speed, and max_settle_time): rises steadily, and ends below 1 when the heap
  /// comes to rest early.
  double fraction = 0.0;
};

/// Where a run sent to Slurm is, as squeue last said.
struct TaskPlacement {
  std::string task;    ///< "JOBID_TASK"
  std::string state;   ///< Slurm's: PENDING, RUNNING, COMPLETING, ...
  std::string node;    ///< "" while pending
  std::string reason;  ///< why it is pending ("Resources", "Priority", ...), "" when none
};

/// A running run's progress, for GET /jobs/{id}.
struct RunningRun {
  std::int64_t run_id = 0, job_id = 0;
  RunProgress progress;
  std::optional<TaskPlacement> slurm;  ///< for a run the Slurm executor holds
};

/// How the service runs a repose run, whatever its config says.
struct ReposeRunSettings {
  /// With > 0 the run uses at most that many engine threads (the result records the number used; the
  /// angle does not depend on it).
  int max_threads = 0;
  /// s of wall time between checkpoints in DATA/runs/RUN_ID/checkpoint.bin, from which a run interrupted
  /// by a stop, a crash or a killed machine resumes when it is taken again (to the same bits); < 0: none.
  double checkpoint_interval = 300.0;
};

/// Runs the repose test of `config` (a repose CONFIG.json object, its STL names relative to DATA/stl/ and
/// checked again here: the folder may have changed since submission) and writes DATA/runs/RUN_ID/
/// (config.json, result.json); the result's "result_folder" is "runs/RUN_ID", relative to the data folder.
/// A config that cannot be built or a simulation that stops on a guard is a failed outcome, not an
/// exception; a set `stop` throws engine::RunCancelled.
RunOutcome run_repose(const nlohmann::json& config, const std::filesystem::path& data_dir,
                      std::int64_t run_id, const std::atomic<bool>* stop,
                      const std::function<void(const RunProgress&)>& progress, const ReposeRunSettings& settings = {});

/// Removes a run's checkpoint (a run cancelled by request or failed: nothing will resume it).
void discard_checkpoint(const std::filesystem::path& data_dir, std::int64_t run_id);

}  // namespace ballast::jobs

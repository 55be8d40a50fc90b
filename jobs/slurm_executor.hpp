#pragma once
/// The Slurm executor: the service's queued runs go to a Slurm cluster as job arrays, one array per stage
/// batch, each task running `ballast task` on a compute node that sees the data folder at the same path.
/// The service follows the tasks with squeue and the files the tasks write in the run folders
/// (run_files.hpp), records each run when its outcome file appears, and queues a run again when its task
/// ends without one (slurm.hpp: decide_gone_task). Nothing here runs DEM, and the tasks outlive
/// the service: a restarted service finds them again by the task ids the store keeps.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "jobs/repose_runner.hpp"
#include "jobs/slurm.hpp"
#include "jobs/store.hpp"

namespace ballast::jobs {

/// Whether a run's executor_task is a batch marker ("batch:TOKEN": claimed, sbatch not yet answered), which
/// names no Slurm task yet.
bool is_batch_marker(const std::string& executor_task);

/// The options of `ballast serve --executor slurm`.
struct SlurmOptions {
  std::string partition;    ///< sbatch --partition; "" the cluster's default
  std::string time_limit;   ///< sbatch --time; "" the partition's
  int runs_per_task = 1;    ///< runs one array task makes in turn (short runs: one dispatch for several)
  int max_failures = 3;     ///< task ends without a result before the run is recorded as failed
  std::vector<std::string> sbatch_options;  ///< further sbatch options (--account=..., --mem=...)
  double poll_interval = 1.0;               ///< s between looks at squeue and the run folders
  std::string ballast_exe;                  ///< the binary the tasks run; "" this process's own
};

/// How the executor runs each task.
struct SlurmTaskSettings {
  std::filesystem::path data_dir;  ///< made absolute: the tasks start elsewhere
  int max_tasks = 2;               ///< the array's % limit (--workers)
  int threads_per_task = 1;        ///< --cpus-per-task and the engine's threads (--threads-per-run)
  double checkpoint_interval = 300.0;
};

class SlurmExecutor {
 public:
  /// Records a run's outcome together with what it completes (the service's transaction).
  using Recorder = std::function<void(const RunRow& run, const RunOutcome& outcome)>;

  SlurmExecutor(Store& store, SlurmTaskSettings settings, SlurmOptions options, std::string engine_version,
                Recorder record);

  /// Checks that squeue answers and the partition exists; throws std::runtime_error with Slurm's words.
  void check_cluster();
  /// One round: queued runs go out as arrays; tasks are followed; finished runs are recorded.
  void poll();
  /// scancels the tasks of these runs (a job cancelled by request); the next poll records them cancelled.
  void cancel_runs(const std::vector<std::int64_t>& run_ids);
  /// The runs of a job in Slurm's hands, with their placement and the progress their tasks report.
  std::vector<RunningRun> running(std::int64_t job_id) const;
  /// scancels whatever Slurm tasks the store still names (a start with the local executor takes over).
  static void cancel_leftover_tasks(Store& store);

 private:
  void submit_queued();
  void submit_batch(const std::vector<RunRow>& runs);
  /// `started`: the run is the one its task was making (the lowest id the task still holds).
  void follow(const RunRow& run, const std::map<std::string, SlurmTask>& queue, bool started);
  void end_gone_task(const RunRow& run, const std::string& failure, bool started);
  std::string adopt(const RunRow& run, const std::map<std::string, SlurmTask>& queue);
  std::filesystem::path batch_folder(const std::string& token) const;
  std::filesystem::path task_log(const std::string& task) const;

  Store& store_;
  SlurmTaskSettings settings_;
  SlurmOptions options_;
  std::string engine_version_;
  Recorder record_;
  std::int64_t batches_ = 0;
  std::int64_t max_array_size_ = 1001;  ///< tasks an array may hold (Slurm's MaxArraySize)
  std::map<std::int64_t, int> sbatch_failures_;  ///< by job: sbatch refusals in a row
  std::chrono::steady_clock::time_point next_submit_{};  ///< after a refusal, the next try waits
  std::map<std::int64_t, std::chrono::steady_clock::time_point> gone_since_;  ///< COMPLETED, no outcome seen
  mutable std::mutex mutex_;                     ///< guards running_
  std::map<std::int64_t, RunningRun> running_;
};

}  // namespace ballast::jobs

#pragma once
/// One task of the Slurm executor, in the process Slurm starts on a compute node (`ballast task`): the
/// runs of one line of a batch's runs file, each read from its folder's input.json and made by the very
/// function the service's worker threads call (run_repose), so a run gives the same bits wherever it runs.
/// Progress and outcome go to files in the run's folder (run_files.hpp).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ballast::jobs {

/// How a task makes its runs.
struct TaskOptions {
  std::filesystem::path data_dir;     ///< the service's data folder, at the same path on every node
  std::vector<std::int64_t> run_ids;  ///< made in this order
  int threads = 1;                    ///< engine threads (Slurm's --cpus-per-task)
  double checkpoint_interval = 300.0;  ///< s of wall time; < 0 none
  const std::atomic<bool>* stop = nullptr;  ///< set by SIGTERM (scancel, the time limit)
  std::string host;                         ///< the node's name, for progress
  std::string engine_version;
};

/// The run ids on line `index` (0-based) of a runs file: whitespace-separated, one line per array task.
/// Throws std::runtime_error naming the file and line.
std::vector<std::int64_t> task_run_ids(const std::filesystem::path& runs_file, int index);

/// Makes each run and writes its outcome.json; a run already holding an outcome (a task started again after
/// it wrote one) is skipped, and one whose input cannot be read gets a failed outcome with the reason.
/// Throws engine::RunCancelled when `stop` is set (the run under way keeps its checkpoint and writes no
/// outcome), std::runtime_error when an outcome cannot be written.
void run_task(const TaskOptions& options);

}  // namespace ballast::jobs

#pragma once
/// Slurm's commands as the executor uses them: run a command with a time limit, and read what sbatch,
/// squeue and scontrol print. The parsers are pure functions, so the tests check them on Slurm's own
/// output formats without a cluster.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ballast::jobs {

/// What a finished command left.
struct CommandResult {
  int status = -1;  ///< exit status; -1 when it could not start, was killed or timed out
  /// It did not answer in time and was killed: whatever it was asked may have been done (an sbatch whose
  /// controller took the job before the answer came).
  bool timed_out = false;
  std::string out, err;
  /// "sbatch: error: ..." or "cannot start squeue: ..." in one line, for messages.
  std::string message() const;
};

/// Runs `argv` (argv[0] looked up on PATH) with the environment of this process, and no standard input;
/// kills it after `timeout`.
CommandResult run_command(const std::vector<std::string>& argv,
                          std::chrono::milliseconds timeout = std::chrono::seconds(60));

/// One array task as squeue or scontrol reports it.
struct SlurmTask {
  std::string id;     ///< "JOBID_TASK"
  std::string name;   ///< the job's name
  std::string state;  ///< PENDING, RUNNING, COMPLETED, FAILED, TIMEOUT, CANCELLED, NODE_FAIL, ...
  std::string node;   ///< where it runs or ran ("" while pending)
  std::string reason;
};

/// The job id of `sbatch --parsable`'s answer ("123" or "123;cluster"). Throws std::runtime_error when the
/// answer holds none.
std::string parse_sbatch_job_id(const std::string& out);

/// The squeue format the executor asks for: one line per array task, fields split by '|'.
inline constexpr const char* kSqueueFormat = "%i|%j|%T|%N|%r";
/// The tasks of `squeue -h -r -o kSqueueFormat` by id. A pending array's tasks that squeue still folds
/// into one line ("123_[4-9%2]") are unfolded into one entry each.
std::map<std::string, SlurmTask> parse_squeue(const std::string& out);

/// A task of `scontrol -o show job ID` (the first record), nullopt when the output holds none.
std::optional<SlurmTask> parse_scontrol_job(const std::string& out);

/// What to do with a run whose Slurm task is gone from the queue without leaving an outcome.
struct GoneTaskDecision {
  bool requeue = false;     ///< queue it again (resubmitted)
  bool count_failure = false;  ///< it counts towards the failure limit
  std::string error;        ///< why, for the log or the failed run
};

/// The rule for a vanished task: a time limit with a checkpoint written in this attempt resumes; a time
/// limit without one fails at once (it would time out again); any other end (failed, cancelled from
/// outside, node failure, out of memory, unknown) is queued again until `failures_so_far + 1` reaches
/// `max_failures`, then fails with Slurm's state and reason and the tail of the task's log.
GoneTaskDecision decide_gone_task(const std::optional<SlurmTask>& final_state, bool fresh_checkpoint,
                                  int failures_so_far, int max_failures, const std::string& log_tail);

/// The last `lines` lines of a file ("" when it cannot be read).
std::string file_tail(const std::string& path, int lines = 10);

/// `text` quoted for a POSIX shell.
std::string shell_quote(const std::string& text);

}  // namespace ballast::jobs

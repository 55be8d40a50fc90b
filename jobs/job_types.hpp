#pragma once
/// The job kinds, job and run states, and the rows the store keeps for them: plain structs, JSON kept as
/// text where it is the full input or a result that is passed through.
#include <cstdint>
#include <optional>
#include <string>

namespace ballast::jobs {

/// What a job does.
enum class JobKind : std::uint8_t { Repose, Verification, Calibration, Loop, Lateral };
/// Where a job is in its life; succeeded, failed and cancelled are final.
enum class JobState : std::uint8_t { Queued, Running, Succeeded, Failed, Cancelled };
/// Where a run (one DEM repose test) is.
enum class RunState : std::uint8_t { Queued, Running, Succeeded, Failed, Cancelled };

/// "repose", "verification", "calibration", "loop", "lateral".
const char* kind_name(JobKind kind);
/// The kind of a name; nullopt for an unknown one.
std::optional<JobKind> parse_kind(const std::string& name);
/// "queued", "running", "succeeded", "failed", "cancelled".
const char* state_name(JobState state);
/// The state of a name; nullopt for an unknown one.
std::optional<JobState> parse_job_state(const std::string& name);
/// The same names for runs.
const char* state_name(RunState state);
/// The run state of a name; nullopt for an unknown one.
std::optional<RunState> parse_run_state(const std::string& name);
/// Whether no further change will happen to a job in this state.
bool is_final(JobState state);

/// A job as stored.
struct JobRow {
  std::int64_t id = 0;
  JobKind kind = JobKind::Repose;
  std::string name;
  std::int64_t priority = 0;  ///< higher runs first
  JobState state = JobState::Queued;
  /// The runs the job now waits for: "single", "design" or "verification"; a loop's "predictions",
  /// "sensitivities" or "effect".
  std::string stage;
  std::string request;  ///< the full request as JSON text, every default filled in
  std::string created_at, started_at, finished_at;  ///< ISO 8601 UTC, "" when not yet
  std::string error;                                ///< why it failed, "" otherwise
  std::string result;                               ///< JSON text of the job's outcome, "" until it has one
  std::string engine_version;                       ///< of the server that accepted it
  std::int64_t planned_runs = 0;                    ///< every run the job will make, including later stages
};

/// A run as stored (its result JSON is kept separately: see Store::run_result).
struct RunRow {
  std::int64_t id = 0, job_id = 0;
  std::string stage;    ///< "single", "design" or "verification"
  std::int64_t index = 0;  ///< 0-based within the job's stage, in run order
  RunState state = RunState::Queued;
  std::string parameters;  ///< JSON text: restitution, static_friction, rolling_friction
  std::int64_t seed = 0;
  std::string input;  ///< JSON text of the full repose config the run was made with
  std::string point;  ///< JSON text: for design runs the design point (coded, std order, replicate); else "{}"
  std::string engine_version, started_at, finished_at, error;
  std::optional<double> wall_time;            ///< s
  std::optional<double> angle_deg;            ///< Eq. 2; none without a heap
  std::optional<double> slope_fit_angle_deg;  ///< the second estimate
  bool heap = false;
  std::string heap_reason;    ///< why a finished run measured no heap ("" when it did, or has not finished)
  std::int64_t attempts = 0;  ///< times a worker took it (more than 1 after a restart)
  /// The Slurm array task that runs or ran it ("JOBID_TASK"; "batch:TOKEN" while sbatch is answering), ""
  /// for a worker thread of the service.
  std::string executor_task;
  std::int64_t task_failures = 0;  ///< Slurm tasks that ended without its result (failed, node lost, killed)
};

/// A run to create: what differs between the runs of a job.
struct RunPlan {
  std::string stage;
  std::string parameters;  ///< JSON text
  std::int64_t seed = 0;
  std::string input;  ///< JSON text of the full repose config
  std::string point = "{}";
};

/// The current UTC time as ISO 8601 with milliseconds ("2026-12-14T01:02:03.456Z").
std::string utc_now();

}  // namespace ballast::jobs

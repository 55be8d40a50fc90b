#pragma once
/// The SQLite store: jobs, runs, their angles and measurements, fitted surfaces and lab data sets, with a
/// schema version and forward migrations. The only state of the service besides the result folders. One
/// connection behind a mutex: the workers spend their time in DEM runs, not here, and one writer at a time
/// is what SQLite allows anyway.
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "jobs/job_types.hpp"
#include "jobs/sqlite.hpp"

namespace ballast::jobs {

/// The schema version this build writes; opening an older file migrates it, a newer one is refused.
int current_schema_version();

/// A filter and page over the job list.
struct JobQuery {
  std::optional<JobState> state;
  std::optional<JobKind> kind;
  std::int64_t limit = 50, offset = 0;
};

/// What a finished DEM run left: its measurements and result (without the particles, kept in the data
/// folder).
struct RunOutcome {
  RunState state = RunState::Succeeded;  ///< succeeded, failed or cancelled
  std::string error;                     ///< for failed runs
  double wall_time = 0.0;                ///< s
  bool heap = false;
  std::optional<double> angle_deg, slope_fit_angle_deg;
  double apex_height = 0.0;                  ///< m
  std::vector<double> base_radii;            ///< m, per direction
  std::vector<double> direction_angles_deg;  ///< per direction
  std::vector<std::optional<double>> slope_fit_angles_deg;
  std::string result;  ///< JSON text of result.json without "particles"; "" for failed runs
};

/// A fitted surface as stored: each part JSON text.
struct SurfaceRow {
  std::int64_t job_id = 0;
  std::string response, terms, coefficients, anova, statistics, selection, optimum, grid, data, created_at,
      engine_version;
};

/// A job's lab data set as stored: the raw measurements and their summary (Eqs. 2-7).
struct LabSetRow {
  std::int64_t id = 0, job_id = 0;
  std::string data;    ///< the request's "lab" object as JSON text
  std::int64_t n = 0;  ///< tests
  double mean_deg = 0.0, sd_deg = 0.0, se_deg = 0.0;
  std::string created_at;
};

/// A job as another database held it, for Store::restore_job: the rows verbatim, ids included.
struct RestoredJob {
  JobRow job;
  struct Run {
    RunRow row;
    std::optional<RunOutcome> outcome;  ///< for a finished run (succeeded, failed, cancelled)
  };
  std::vector<Run> runs;
  std::optional<SurfaceRow> surface;
  std::optional<LabSetRow> lab_set;
};

/// The database of the service.
class Store {
 public:
  /// Opens or creates the file and migrates it to current_schema_version(). Throws StoreError. A file that
  /// cannot be written, or any file with OpenMode::ReadOnly, is only read: it must be at the current
  /// version already, and every write throws StoreError.
  explicit Store(const std::string& path, OpenMode mode = OpenMode::ReadWrite);
  /// Whether the store cannot write, and why ("" when it can).
  bool read_only() const { return db_.read_only(); }
  const std::string& read_only_reason() const { return db_.read_only_reason(); }
  /// The file's schema version after opening.
  int schema_version();

  /// Runs `body` in one transaction (BEGIN IMMEDIATE ... COMMIT; rolled back if it throws). Nested calls
  /// join the outer transaction.
  void transaction(const std::function<void()>& body);

  /// Inserts a job and its first runs in one transaction; returns its id.
  std::int64_t create_job(JobKind kind, const std::string& name, std::int64_t priority,
                          const std::string& request, const std::string& stage, std::int64_t planned_runs,
                          const std::vector<RunPlan>& runs, const std::string& engine_version);
  /// Inserts a job exported from another database with its own job and run ids, in one transaction; a run
  /// that was running there is queued here. Throws Conflict when one of the ids is already taken.
  void restore_job(const RestoredJob& restored);
  /// Adds runs of a new stage to a job and moves the job to that stage.
  void add_stage(std::int64_t job_id, const std::string& stage, const std::vector<RunPlan>& runs);
  /// The job, or nullopt.
  std::optional<JobRow> job(std::int64_t id);
  /// Jobs matching the query, newest first, and how many match in all.
  std::pair<std::vector<JobRow>, std::int64_t> jobs(const JobQuery& query);
  /// The runs of a job in stage and run order.
  std::vector<RunRow> runs_of(std::int64_t job_id);
  /// The run, or nullopt.
  std::optional<RunRow> run(std::int64_t id);
  /// The run's stored result JSON text ("" if none).
  std::string run_result(std::int64_t id);
  /// How many runs are in each state, for /health: {queued, running}.
  std::pair<std::int64_t, std::int64_t> run_counts();
  /// Jobs queued or running.
  std::int64_t unfinished_jobs();

  /// Takes the next queued run (highest job priority, then oldest job, then run order) of a job that is
  /// not final, marks it running and its job running; nullopt when none is waiting.
  std::optional<RunRow> claim_next_run(const std::string& engine_version);
  /// Takes up to `max_runs` queued runs of one stage (that of the run claim_next_run would take), in run
  /// order, in one transaction: each marked running with `executor_task` (the Slurm executor's batch marker).
  std::vector<RunRow> claim_stage_runs(const std::string& engine_version, std::int64_t max_runs,
                                       const std::string& executor_task);
  /// Records where a running run runs ("" for nowhere yet): its Slurm task, once sbatch has named it.
  void set_executor_task(std::int64_t run_id, const std::string& executor_task);
  /// The running runs an executor outside this process holds (executor_task set), by id.
  std::vector<RunRow> runs_in_executor();
  /// Stores a finished run: its state, angle, measurements and result, in the caller's transaction.
  void record_run(std::int64_t run_id, const RunOutcome& outcome);
  /// Puts a running run whose Slurm task ended without a result back in the queue, counting the end as one
  /// of its task failures or not (a time limit it resumes from).
  void requeue_after_task_end(std::int64_t run_id, bool count_failure);
  /// Puts a running run back in the queue (a shutdown interrupted it); cancelled instead when its job was.
  void requeue_run(std::int64_t run_id);
  /// At start-up: every run left running by a process that died goes back to the queue (or is cancelled,
  /// when its job was cancelled before the run could stop); returns how many were queued. With
  /// `keep_executor_runs` the runs held by Slurm tasks (executor_task set) stay running: they outlive the
  /// service, which follows them again.
  std::int64_t requeue_interrupted_runs(bool keep_executor_runs = false);

  /// Marks a job final with its result or error (in the caller's transaction).
  void finish_job(std::int64_t job_id, JobState state, const std::string& result, const std::string& error);
  /// Cancels a job that is not final: it and its queued runs become cancelled. Returns the ids of its
  /// running runs (which the caller stops), or throws Conflict when the job is already final.
  std::vector<std::int64_t> cancel_job(std::int64_t job_id);
  /// Jobs not final whose current stage has no queued or running run (left so by a crash between a run's
  /// commit and the next stage, which cannot happen inside one transaction, or by an old version).
  std::vector<std::int64_t> stalled_jobs();

  /// Stores a job's fitted surface (one per job).
  void save_surface(const SurfaceRow& surface);
  /// The job's surface, or nullopt.
  std::optional<SurfaceRow> surface(std::int64_t job_id);
  /// Stores the lab data set a job was given and its summary.
  void save_lab_set(std::int64_t job_id, const std::string& data, std::size_t n, double mean_deg, double sd_deg,
                    double se_deg);
  /// The lab data set a job was given, or nullopt.
  std::optional<LabSetRow> lab_set(std::int64_t job_id);
  /// How many rows a table has (for tests and /health).
  std::int64_t count_rows(const std::string& table);

 private:
  void migrate();
  Database db_;
  std::recursive_mutex mutex_;
  int depth_ = 0;  ///< transaction nesting
};

}  // namespace ballast::jobs

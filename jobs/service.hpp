#pragma once
/// The job service without HTTP: the store, the queue of runs and the worker threads that run them. A
/// job's runs spread over the workers; a run's result is committed in one transaction with whatever the
/// run completes (the next stage's runs, the surface, the job's end), so a crash at any moment leaves
/// either the run done and its consequences recorded, or neither.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jobs/job_request.hpp"
#include "jobs/repose_runner.hpp"
#include "jobs/slurm_executor.hpp"
#include "jobs/store.hpp"

namespace ballast::jobs {

/// Where the service keeps its state and how many runs it makes at once.
struct ServiceOptions {
  std::string database = "ballast.db";  ///< the SQLite file
  std::string data_dir = "ballast-data";  ///< result folders DATA/runs/RUN_ID/, STL stones DATA/stl/
  int workers = 2;                        ///< runs at once
  /// Engine threads per run; 0 shares the machine's cores out among the workers (engine_threads_per_run).
  int threads_per_run = 0;
  /// Jobs queued or running at most; a further submission is refused (HTTP 429) until one finishes.
  int max_unfinished_jobs = 100;
  /// s of wall time between a run's checkpoints (ReposeRunSettings); < 0 writes none.
  double checkpoint_interval = 300.0;
  /// The nice value of the worker threads and the engine threads they start (0-19): the HTTP threads keep
  /// theirs, so reads stay quick while every core runs DEM. Linux's nice is per thread, and threads inherit
  /// their creator's.
  int worker_nice = 10;
  /// Where runs are made: "local" (the worker threads) or "slurm" (job arrays; `workers` is then the tasks
  /// in flight per array and `threads_per_run` the CPUs of each task, 1 when 0).
  std::string executor = "local";
  SlurmOptions slurm{};
  /// Only read the database (serve an archive, a copy on a read-only share); a database that cannot be
  /// written is only read too. Then no worker starts, and submit and cancel throw StoreError (HTTP 503).
  bool read_only = false;
};

/// The cores this process may run on: those of its CPU affinity (taskset, docker --cpuset-cpus), and no
/// more than a cgroup CPU quota allows (docker --cpus), where either is set; at least one.
unsigned available_cores();

/// The engine threads each run of the service gets: `threads_per_run` when set, else the cores divided among
/// the workers, at least one. A run's own `threads` is lowered to it, never raised. Runs at once must not ask
/// for more threads than there are cores: the engine's threads meet at two barriers a step, and a thread
/// that waits for a core at each one makes the run several times slower. (Two lift benchmarks of two
/// threads each on this 2-core machine took 420-500 us a step against 85-120 us for two of one thread
/// each.) The engine's SharingPolicy now finds that out and runs such loops alone, but only after timing
/// both ways; the share keeps runs predictable, at the price of one idle core for a run left alone at the
/// end of a stage. Results do not depend on the thread count, so the share changes only the wall time.
int engine_threads_per_run(const ServiceOptions& options, unsigned cores = available_cores());

/// The queue and its workers over one store.
class Service {
 public:
  /// Opens the store (migrating it); no worker runs until start().
  explicit Service(ServiceOptions options);
  /// Stops the workers (their runs go back to the queue).
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  /// Makes DATA/ and DATA/stl/, re-queues runs a dead process left running, finishes stages a crash left
  /// complete (or fails their jobs with the reason), starts workers. On a read-only store it does none of
  /// these: the jobs stay as the file holds them.
  void start();
  /// Stops the workers within a step of their runs; interrupted runs are queued again, not lost.
  void stop();

  /// Stores the job, its first runs and its lab data set; returns the id. The request must be normalised;
  /// throws RequestError when a file it names is not inside DATA/stl/ (check_request_files).
  std::int64_t submit(const JobRequest& request);
  /// Cancels a job: queued runs are dropped and running ones stop within a step. Throws NotFound or
  /// Conflict (already final).
  JobRow cancel(std::int64_t job_id);
  /// The progress of the runs now running for a job.
  std::vector<RunningRun> running_runs(std::int64_t job_id) const;

  /// The store, for reads.
  Store& store() { return store_; }
  /// Whether the service only reads its database (ServiceOptions::read_only, or a file it cannot write).
  bool read_only() const { return store_.read_only(); }
  /// Worker threads (with Slurm: the tasks of an array in flight at once).
  int workers() const { return options_.workers; }
  /// "local" or "slurm".
  const std::string& executor() const { return options_.executor; }
  /// Engine threads a run may use (engine_threads_per_run).
  int threads_per_run() const { return threads_per_run_; }

 private:
  void work();
  void follow_slurm();
  /// Throws StoreError naming the reason when the store is read-only.
  void refuse_writes_if_read_only() const;
  void execute(const RunRow& run);
  /// Records a finished run with what it completes in one transaction, tried again on a busy database.
  void record(const RunRow& run, const RunOutcome& outcome);
  void advance(std::int64_t job_id);
  void start_next_stage(const JobRow& job, const JobRequest& request, const std::vector<RunRow>& runs);
  /// A verification's or a calibration's end: the optimum, the verification report and the lateral test.
  void finish_verified(const JobRow& job, const JobRequest& request, const std::vector<RunRow>& runs);

  ServiceOptions options_;
  int threads_per_run_;
  Store store_;
  std::unique_ptr<SlurmExecutor> slurm_;  ///< with executor "slurm"
  std::vector<std::thread> threads_;
  std::atomic<bool> stopping_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  mutable std::mutex runs_mutex_;  ///< guards the two maps below, and pairs cancel() with run start
  std::map<std::int64_t, std::shared_ptr<std::atomic<bool>>> stop_flags_;
  std::map<std::int64_t, RunningRun> running_;
};

}  // namespace ballast::jobs

#include "jobs/service.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "jobs/data_folder.hpp"
#include "jobs/errors.hpp"
#include "jobs/fault_points.hpp"
#include "jobs/lateral_runner.hpp"
#include "jobs/pipeline.hpp"
#include "stats/errors.hpp"

namespace ballast::jobs {

using nlohmann::json;

namespace {
// Times a finished run's transaction is tried before the run is left for the next start to queue again.
constexpr int kRecordAttempts = 3;
}  // namespace

unsigned available_cores() {
  unsigned cores = std::max(1u, std::thread::hardware_concurrency());  // counts the host's, whatever the limits
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) cores = std::max(1, CPU_COUNT(&set));
  // cgroup v2: "QUOTA PERIOD" in microseconds, or "max PERIOD" without a quota.
  std::ifstream limit("/sys/fs/cgroup/cpu.max");
  std::string quota;
  double period = 0.0;
  if (limit >> quota >> period && quota != "max" && period > 0.0) {
    const double allowed = std::ceil(std::strtod(quota.c_str(), nullptr) / period);
    if (allowed >= 1.0 && allowed < cores) cores = static_cast<unsigned>(allowed);
  }
  return cores;
}

int engine_threads_per_run(const ServiceOptions& options, unsigned cores) {
  if (options.threads_per_run > 0) return options.threads_per_run;
  const int machine = std::max(1, static_cast<int>(cores));  // hardware_concurrency may not know: 0
  return std::max(1, machine / std::max(1, options.workers));
}

Service::Service(ServiceOptions options)
    : options_(std::move(options)),
      threads_per_run_(engine_threads_per_run(options_)),
      store_(options_.database, options_.read_only ? OpenMode::ReadOnly : OpenMode::ReadWrite) {
  if (options_.workers < 0) throw std::invalid_argument("workers must be >= 0");
  if (options_.threads_per_run < 0) throw std::invalid_argument("threads_per_run must be >= 0 (0: share the cores)");
  if (options_.executor == "slurm") {
    // A compute node's cores are Slurm's to share out: a task gets the CPUs it asks for, one by default.
    threads_per_run_ = options_.threads_per_run > 0 ? options_.threads_per_run : 1;
    slurm_ = std::make_unique<SlurmExecutor>(
        store_, SlurmTaskSettings{options_.data_dir, std::max(1, options_.workers), threads_per_run_,
                                  options_.checkpoint_interval},
        options_.slurm, engine::engine_version(), [this](const RunRow& run, const RunOutcome& outcome) {
          record(run, outcome);
        });
  } else if (options_.executor != "local") {
    throw std::invalid_argument("executor must be \"local\" or \"slurm\", not \"" + options_.executor + "\"");
  }
}

Service::~Service() { stop(); }

void Service::start() {
  if (read_only()) {
    std::cerr << "ballast serve: the database " << options_.database << " is read-only ("
              << store_.read_only_reason() << "): serving reads only, no worker runs, writes answer 503\n";
    return;
  }
  std::filesystem::create_directories(options_.data_dir);
  std::filesystem::create_directories(stl_folder(options_.data_dir));
  if (slurm_) {
    slurm_->check_cluster();
  } else {
    SlurmExecutor::cancel_leftover_tasks(store_);
  }
  // Runs in Slurm tasks outlive the service: the executor follows them again rather than queue them twice.
  const std::int64_t requeued = store_.requeue_interrupted_runs(slurm_ != nullptr);
  if (requeued > 0) std::cerr << "ballast serve: " << requeued << " interrupted run(s) queued again\n";
  for (std::int64_t job : store_.stalled_jobs()) store_.transaction([&] { advance(job); });
  stopping_ = false;
  if (slurm_) {
    threads_.emplace_back([this] { follow_slurm(); });
    return;
  }
  for (int i = 0; i < options_.workers; ++i) threads_.emplace_back([this] { work(); });
}

void Service::follow_slurm() {
  const auto interval = std::chrono::duration<double>(options_.slurm.poll_interval);
  while (!stopping_) {
    try {
      slurm_->poll();
    } catch (const std::exception& error) {
      std::cerr << "ballast serve: Slurm executor: " << error.what() << "\n";
    }
    std::unique_lock lock(wake_mutex_);
    wake_.wait_for(lock, interval, [this] { return stopping_.load(); });
  }
}

void Service::stop() {
  stopping_ = true;
  {
    std::lock_guard lock(runs_mutex_);
    for (auto& [id, flag] : stop_flags_) *flag = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
}

void Service::refuse_writes_if_read_only() const {
  if (!read_only()) return;
  throw StoreError("the database " + options_.database + " is read-only (" + store_.read_only_reason() +
                   "): this server only serves reads; submit and cancel on a server whose database can "
                   "be written");
}

std::int64_t Service::submit(const JobRequest& given) {
  refuse_writes_if_read_only();
  // A loop may take its model from a finished calibration of this service.
  JobRequest request =
      given.kind == JobKind::Loop && given.full.contains("calibration_job")
          ? with_calibration_model(given, store_.job(given.full.at("calibration_job").get<std::int64_t>()),
                                   store_.surface(given.full.at("calibration_job").get<std::int64_t>()))
          : given;
  request.stl_dir = stl_folder(options_.data_dir);
  check_request_files(request, request.stl_dir);
  if (request.kind == JobKind::Loop) check_loop_knobs(request);
  // Counted before the transaction: two submissions racing past a full queue by one are harmless, a queue
  // that grows without end is not.
  if (const std::int64_t unfinished = store_.unfinished_jobs(); unfinished >= options_.max_unfinished_jobs) {
    throw QueueFull("the queue holds " + std::to_string(unfinished) + " unfinished jobs, the most this server takes (" +
                        std::to_string(options_.max_unfinished_jobs) + ", --max-queued-jobs); submit again when one finishes",
                    60);
  }
  std::int64_t id = 0;
  // The job and its lab data set together: a crash between the two would leave a job without the data its
  // target came from.
  store_.transaction([&] {
    id = store_.create_job(request.kind, request.name, request.priority, request.full.dump(),
                           first_stage(request.kind), planned_run_count(request), first_stage_runs(request),
                           engine::engine_version());
    if (!request.target.lab_angles_deg.empty() && request.full.contains("lab")) {
      store_.save_lab_set(id, request.full["lab"].dump(), request.target.lab_angles_deg.size(),
                          request.target.mean_deg, request.target.lab_sd_deg.value_or(0.0),
                          request.target.tolerance_deg);
    }
  });
  wake_.notify_all();
  return id;
}

JobRow Service::cancel(std::int64_t job_id) {
  refuse_writes_if_read_only();
  std::vector<std::int64_t> running;
  {
    std::lock_guard lock(runs_mutex_);
    running = store_.cancel_job(job_id);
    for (std::int64_t run : running) {
      const auto it = stop_flags_.find(run);
      if (it != stop_flags_.end()) *it->second = true;
    }
  }
  if (slurm_) slurm_->cancel_runs(running);
  return *store_.job(job_id);
}

std::vector<RunningRun> Service::running_runs(std::int64_t job_id) const {
  if (slurm_) return slurm_->running(job_id);
  std::lock_guard lock(runs_mutex_);
  std::vector<RunningRun> out;
  for (const auto& [id, run] : running_) {
    if (run.job_id == job_id) out.push_back(run);
  }
  return out;
}

void Service::work() {
  // This thread only: setpriority on a thread id changes that thread's nice value (Linux).
  if (options_.worker_nice > 0 && ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), options_.worker_nice) != 0) {
    std::cerr << "ballast serve: cannot lower the workers' priority; runs compete with requests\n";
  }
  while (!stopping_) {
    std::optional<RunRow> run;
    try {
      run = store_.claim_next_run(engine::engine_version());
    } catch (const std::exception& error) {
      std::cerr << "ballast serve: cannot claim a run: " << error.what() << "\n";
    }
    if (!run) {
      std::unique_lock lock(wake_mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(250));
      continue;
    }
    // execute() handles the run's own failures; this keeps the worker alive whatever else goes wrong.
    try {
      execute(*run);
    } catch (const std::exception& error) {
      std::cerr << "ballast serve: run " << run->id << ": " << error.what() << "\n";
    } catch (...) {
      std::cerr << "ballast serve: run " << run->id << ": unknown exception\n";
    }
  }
}

void Service::execute(const RunRow& run) {
  auto flag = std::make_shared<std::atomic<bool>>(false);
  {
    // Registered under the same lock cancel() takes, then checked: a cancel between the claim and here
    // still stops this run.
    std::lock_guard lock(runs_mutex_);
    stop_flags_[run.id] = flag;
    running_[run.id] = {run.id, run.job_id, {"fill", 0.0, 0.0}, std::nullopt};
    try {
      const auto job = store_.job(run.job_id);
      if (!job || job->state == JobState::Cancelled) *flag = true;
    } catch (const StoreError& error) {
      std::cerr << "ballast serve: cannot read job " << run.job_id << ": " << error.what() << "\n";
    }
    if (stopping_) *flag = true;
  }
  RunOutcome outcome;
  bool interrupted = false;
  // Whatever stops the run but a cancel is a failed outcome with the reason (run_test); the worker goes on.
  try {
    outcome =
        run_test(json::parse(run.input), options_.data_dir, run.id, flag.get(), [&](const RunProgress& p) {
          std::lock_guard lock(runs_mutex_);
          running_[run.id].progress = p;
        }, ReposeRunSettings{threads_per_run_, options_.checkpoint_interval});
  } catch (const engine::RunCancelled&) {
    interrupted = stopping_;
    if (!interrupted) discard_checkpoint(options_.data_dir, run.id);  // cancelled by request
    outcome = RunOutcome{};
    outcome.state = RunState::Cancelled;
    outcome.error = "cancelled";
  } catch (const std::exception& error) {  // the stored input is not JSON
    outcome = RunOutcome{};
    outcome.state = RunState::Failed;
    outcome.error = std::string("the run stopped on an unexpected error: ") + error.what();
  } catch (...) {
    outcome = RunOutcome{};
    outcome.state = RunState::Failed;
    outcome.error = "the run stopped on an unexpected error of unknown type";
  }
  {
    std::lock_guard lock(runs_mutex_);
    stop_flags_.erase(run.id);
    running_.erase(run.id);
  }
  if (interrupted) {
    try {
      store_.requeue_run(run.id);
    } catch (const std::exception& error) {
      std::cerr << "ballast serve: cannot queue run " << run.id
                << " again (the next start will): " << error.what() << "\n";
    }
    return;
  }
  record(run, outcome);
}

void Service::record(const RunRow& run, const RunOutcome& outcome) {
  // The run, its measurements and what it completes commit together. advance() turns the pipeline's own
  // errors into a failed job, so what fails here is the database (busy, full): try again a little later, and
  // if it still fails leave the run marked running, which the next start queues again.
  fault_point("run-commit-before");
  for (int attempt = 1;; ++attempt) {
    try {
      store_.transaction([&] {
        store_.record_run(run.id, outcome);
        fault_point("run-commit-inside");
        advance(run.job_id);
      });
      fault_point("run-commit-after");
      break;
    } catch (const std::exception& error) {
      std::cerr << "ballast serve: cannot record run " << run.id << " (attempt " << attempt
                << "): " << error.what() << "\n";
      if (attempt == kRecordAttempts) break;
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
  wake_.notify_all();
}

void Service::advance(std::int64_t job_id) {
  const auto job = store_.job(job_id);
  if (!job || is_final(job->state)) return;
  std::vector<RunRow> stage_runs;
  for (RunRow& r : store_.runs_of(job_id)) {
    if (r.stage != job->stage) continue;
    if (r.state == RunState::Queued || r.state == RunState::Running) return;
    stage_runs.push_back(std::move(r));
  }
  try {
    JobRequest request = stored_request(job->request);
    request.stl_dir = stl_folder(options_.data_dir);
    start_next_stage(*job, request, stage_runs);
  } catch (const stats::InputError& error) {
    store_.finish_job(job_id, JobState::Failed, "", std::string(job->stage) + " stage: " + error.what());
  } catch (const RequestError& error) {
    store_.finish_job(job_id, JobState::Failed, "", std::string("stored request: ") + error.what());
  } catch (const nlohmann::json::exception& error) {
    store_.finish_job(job_id, JobState::Failed, "", std::string("stored data: ") + error.what());
  } catch (const StoreError&) {
    throw;  // the database, not the job: the caller's transaction rolls back and is tried again
  } catch (const std::exception& error) {
    // A defect or a hand-edited file must not leave the job waiting for ever, nor stop the server.
    store_.finish_job(job_id, JobState::Failed, "",
                      std::string(job->stage) + " stage: unexpected error: " + error.what());
  }
}

void Service::start_next_stage(const JobRow& job, const JobRequest& request, const std::vector<RunRow>& runs) {
  if (job.kind == JobKind::Loop) {
    // A loop's stages read every run the job has made (the predictions stay the reference throughout).
    const std::vector<RunRow> all = store_.runs_of(job.id);
    std::vector<std::string> results;
    for (const RunRow& run : all) results.push_back(store_.run_result(run.id));
    const LoopStep step = advance_loop(request, job.stage, all, results);
    if (step.next_stage.empty()) {
      store_.finish_job(job.id, JobState::Succeeded, step.report.dump(), "");
    } else {
      store_.add_stage(job.id, step.next_stage, step.runs);
    }
    return;
  }
  if (job.stage == "single") {
    const RunRow& run = runs.at(0);
    if (run.state != RunState::Succeeded) {
      store_.finish_job(job.id, JobState::Failed, "", "run " + std::to_string(run.id) + " " + state_name(run.state) + ": " + run.error);
      return;
    }
    if (job.kind == JobKind::Lateral) {
      store_.finish_job(job.id, JobState::Succeeded, lateral_job_result(run, store_.run_result(run.id)).dump(), "");
      return;
    }
    const json result = {{"run_id", run.id}, {"heap", run.heap},
                         {"angle_of_repose_deg", run.angle_deg ? json(*run.angle_deg) : json(nullptr)},
                         {"slope_fit_angle_deg", run.slope_fit_angle_deg ? json(*run.slope_fit_angle_deg) : json(nullptr)},
                         {"parameters", json::parse(run.parameters)}, {"seed", run.seed}};
    store_.finish_job(job.id, JobState::Succeeded, result.dump(), "");
    return;
  }
  if (job.stage == "design") {
    CalibrationAnalysis analysis = analyse_design(request, runs, engine::engine_version());
    analysis.surface.job_id = job.id;
    store_.save_surface(analysis.surface);
    if (request.verification.repeats > 0) {
      store_.add_stage(job.id, "verification", verification_runs(request, analysis.best_parameters));
    } else if (ends_with_lateral(request)) {
      store_.add_stage(job.id, "lateral", lateral_stage_runs(request, analysis.best_parameters));
    } else {
      store_.finish_job(job.id, JobState::Succeeded, analysis.summary.dump(), "");
    }
    return;
  }
  // The optimum verified by repose runs, then (when asked) by a lateral test, which ends the calibration.
  if (job.stage == "verification" && ends_with_lateral(request)) {
    (void)verification_report(request, runs);  // a verification that cannot be reported fails the job now
    store_.add_stage(job.id, "lateral", lateral_stage_runs(request, json::parse(runs.at(0).parameters)));
    return;
  }
  finish_verified(job, request, runs);
}

void Service::finish_verified(const JobRow& job, const JobRequest& request, const std::vector<RunRow>& runs) {
  json result = json::object();
  if (job.kind == JobKind::Calibration) {
    const auto surface = store_.surface(job.id);
    if (!surface) throw std::runtime_error("the design stage's surface is missing from the database");
    const json optimum = json::parse(surface->optimum);
    result = {{"optimum", optimum.at("best")}, {"optimum_status", optimum.at("status")},
              {"parameters", json::parse(runs.at(0).parameters)}};
  }
  std::vector<RunRow> verification;
  const std::vector<RunRow> all = job.stage == "verification" ? runs : store_.runs_of(job.id);
  for (const RunRow& run : all) {
    if (run.stage == "verification") verification.push_back(run);
  }
  if (!verification.empty()) result["verification"] = verification_report(request, verification);
  if (job.stage == "lateral") {
    const RunRow& run = runs.at(0);
    if (run.state != RunState::Succeeded) {
      store_.finish_job(job.id, JobState::Failed, "",
                        "lateral stage: run " + std::to_string(run.id) + " " + state_name(run.state) + ": " + run.error);
      return;
    }
    result["lateral"] = lateral_job_result(run, store_.run_result(run.id));
  }
  store_.finish_job(job.id, JobState::Succeeded, result.dump(), "");
}

}  // namespace ballast::jobs

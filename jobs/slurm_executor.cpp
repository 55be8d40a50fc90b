#include "jobs/slurm_executor.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "jobs/data_folder.hpp"
#include "jobs/run_files.hpp"
#include "jobs/run_task.hpp"
#include "scene/result_writer.hpp"

namespace ballast::jobs {

namespace fs = std::filesystem;

namespace {

constexpr const char* kBatchMarker = "batch:";
constexpr const char* kJobNamePrefix = "ballast-";
// Polls a failing sbatch is tried on before the batch's runs are recorded as failed with its words: a
// controller restarting answers again within seconds, a partition that does not exist never.
constexpr int kSbatchAttempts = 3;
constexpr std::chrono::seconds kSbatchRetryDelay{10};
// How long a task that ended COMPLETED may take to show its outcome file here (NFS attribute caching).
constexpr std::chrono::seconds kOutcomeGrace{60};

// Slurm's states of a job that has not ended.
bool is_active_state(const std::string& state) {
  static const std::set<std::string> kActive = {"PENDING",   "RUNNING",  "SUSPENDED", "COMPLETING", "CONFIGURING",
                                                "REQUEUED",  "REQUEUE_HOLD", "REQUEUE_FED", "RESIZING", "SIGNALING",
                                                "STAGE_OUT", "STOPPED"};
  return kActive.count(state) > 0;
}

std::string user_id() { return std::to_string(::getuid()); }

std::string this_executable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? "ballast" : self.string();
}

std::string token_of(const std::string& executor_task) { return executor_task.substr(std::string(kBatchMarker).size()); }


// A checkpoint written after the run's input (rewritten at every submission): the attempt that just ended
// made progress, so resuming from it is not a loop.
bool fresh_checkpoint(const fs::path& data_dir, std::int64_t run_id) {
  std::error_code error;
  const fs::path checkpoint = run_folder(data_dir, run_id) / "checkpoint.bin";
  const auto written = fs::last_write_time(checkpoint, error);
  if (error) return false;
  const auto submitted = fs::last_write_time(run_input_file(data_dir, run_id), error);
  return error || written > submitted;
}

RunOutcome failed_outcome(const std::string& error) {
  RunOutcome outcome;
  outcome.state = RunState::Failed;
  outcome.error = error;
  return outcome;
}

}  // namespace

SlurmExecutor::SlurmExecutor(Store& store, SlurmTaskSettings settings, SlurmOptions options,
                             std::string engine_version, Recorder record)
    : store_(store),
      settings_(std::move(settings)),
      options_(std::move(options)),
      engine_version_(std::move(engine_version)),
      record_(std::move(record)) {
  settings_.data_dir = fs::absolute(settings_.data_dir);
  if (options_.ballast_exe.empty()) options_.ballast_exe = this_executable();
  if (options_.runs_per_task < 1) throw std::invalid_argument("runs_per_task must be >= 1");
  if (options_.max_failures < 1) throw std::invalid_argument("max_failures must be >= 1");
}

void SlurmExecutor::check_cluster() {
  const CommandResult queue = run_command({"squeue", "-h", "-u", user_id(), "-o", "%i"}, std::chrono::seconds(30));
  if (queue.status != 0) throw std::runtime_error("squeue does not answer: " + queue.message());
  // An array may hold at most MaxArraySize - 1 as its last index (default 1001): larger stages go out as
  // several arrays.
  const CommandResult config = run_command({"scontrol", "show", "config"});
  const auto at = config.out.find("MaxArraySize");
  if (config.status == 0 && at != std::string::npos) {
    const auto eq = config.out.find('=', at);
    try {
      max_array_size_ = std::max<std::int64_t>(1, std::stoll(config.out.substr(eq + 1)));
    } catch (const std::exception&) {
      // Slurm's default stands.
    }
  }
  if (!options_.partition.empty()) {
    const CommandResult info = run_command({"sinfo", "-h", "-p", options_.partition, "-o", "%P"});
    if (info.status != 0 || info.out.empty()) {
      throw std::runtime_error("--slurm-partition: the cluster has no partition '" + options_.partition +
                               "'" + (info.status != 0 ? ": " + info.message() : ""));
    }
  }
}

bool is_batch_marker(const std::string& executor_task) { return executor_task.rfind(kBatchMarker, 0) == 0; }

fs::path SlurmExecutor::batch_folder(const std::string& token) const { return settings_.data_dir / "slurm" / token; }

fs::path SlurmExecutor::task_log(const std::string& task) const {
  return settings_.data_dir / "slurm" / "logs" / (task + ".log");
}

void SlurmExecutor::poll() {
  submit_queued();
  const std::vector<RunRow> held = store_.runs_in_executor();
  if (held.empty()) {
    std::lock_guard lock(mutex_);
    running_.clear();
    return;
  }
  const CommandResult queue =
      run_command({"squeue", "-h", "-a", "-r", "-u", user_id(), "-o", kSqueueFormat}, std::chrono::seconds(30));
  if (queue.status != 0) {
    // Nothing can be told of a task while the controller does not answer; the next poll tries again.
    std::cerr << "ballast serve: squeue: " << queue.message() << "\n";
    return;
  }
  const std::map<std::string, SlurmTask> tasks = parse_squeue(queue.out);
  // A task makes its line's runs in id order: of the runs it still holds, the lowest is the one it was
  // making, and the others had not started.
  std::map<std::string, std::int64_t> making;
  for (const RunRow& run : held) {
    if (!making.count(run.executor_task)) making[run.executor_task] = run.id;
  }
  std::set<std::int64_t> held_ids;
  for (const RunRow& run : held) {
    held_ids.insert(run.id);
    try {
      follow(run, tasks, making.at(run.executor_task) == run.id);
    } catch (const std::exception& error) {
      std::cerr << "ballast serve: run " << run.id << " (Slurm task " << run.executor_task << "): " << error.what() << "\n";
    }
  }
  std::lock_guard lock(mutex_);
  for (auto it = running_.begin(); it != running_.end();) {
    it = held_ids.count(it->first) ? std::next(it) : running_.erase(it);
  }
}

void SlurmExecutor::submit_queued() {
  if (std::chrono::steady_clock::now() < next_submit_) return;
  // A few batches a round: a flood of jobs goes out over the next rounds rather than holding up the follow.
  for (int batch = 0; batch < 8; ++batch) {
    const std::string token = std::to_string(::getpid()) + "-" +
                              std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                 std::chrono::system_clock::now().time_since_epoch())
                                                 .count()) +
                              "-" + std::to_string(++batches_);
    const std::vector<RunRow> runs =
        store_.claim_stage_runs(engine_version_, max_array_size_ * options_.runs_per_task, kBatchMarker + token);
    if (runs.empty()) return;
    submit_batch(runs);
  }
}

void SlurmExecutor::submit_batch(const std::vector<RunRow>& runs) {
  const std::string token = token_of(runs.front().executor_task);
  const fs::path folder = batch_folder(token);
  const std::int64_t job_id = runs.front().job_id;
  const auto per_task = static_cast<std::size_t>(options_.runs_per_task);
  const std::size_t task_count = (runs.size() + per_task - 1) / per_task;
  std::string sbatch_error;
  try {
    fs::create_directories(folder);
    fs::create_directories(settings_.data_dir / "slurm" / "logs");
    std::ostringstream lines;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const RunRow& run = runs[k];
      std::error_code ignored;
      fs::create_directories(run_folder(settings_.data_dir, run.id));
      fs::remove(run_outcome_file(settings_.data_dir, run.id), ignored);
      fs::remove(run_progress_file(settings_.data_dir, run.id), ignored);
      write_json_file_atomically(run_input_file(settings_.data_dir, run.id), nlohmann::json::parse(run.input));
      lines << run.id << ((k + 1) % per_task == 0 || k + 1 == runs.size() ? "\n" : " ");
    }
    scene::write_file_atomically(folder.string(), "runs.txt", lines.str());
    std::ostringstream script;
    script << "#!/bin/sh\n# Written by ballast serve for job " << job_id << ": array task $SLURM_ARRAY_TASK_ID makes the runs "
           << "on its line of runs.txt.\nexec " << shell_quote(options_.ballast_exe) << " task --data "
           << shell_quote(settings_.data_dir.string()) << " --runs-file " << shell_quote((folder / "runs.txt").string())
           << " --threads " << settings_.threads_per_task << " --checkpoint-interval " << settings_.checkpoint_interval
           << "\n";
    scene::write_file_atomically(folder.string(), "task.sh", script.str());
  } catch (const std::exception& error) {
    sbatch_error = std::string("cannot write the batch's files: ") + error.what();
  }
  const auto job = store_.job(job_id);
  if (sbatch_error.empty()) {
    std::vector<std::string> args = {
        "sbatch", "--parsable", std::string("--job-name=") + kJobNamePrefix + token,
        "--array=0-" + std::to_string(task_count - 1) + "%" + std::to_string(settings_.max_tasks),
        "--cpus-per-task=" + std::to_string(settings_.threads_per_task),
        // Slurm's nice lowers a job's priority and only an operator may make it negative: 0 for the highest
        // ballast priority (1000), 2000 for the lowest (-1000).
        "--nice=" + std::to_string(1000 - (job ? job->priority : 0)), "--chdir=" + settings_.data_dir.string(),
        "--output=" + (settings_.data_dir / "slurm" / "logs" / "%A_%a.log").string()};
    if (!options_.partition.empty()) args.push_back("--partition=" + options_.partition);
    if (!options_.time_limit.empty()) args.push_back("--time=" + options_.time_limit);
    for (const std::string& extra : options_.sbatch_options) args.push_back(extra);
    args.push_back((folder / "task.sh").string());
    const CommandResult submitted = run_command(args);
    std::string array;
    if (submitted.status == 0) {
      try {
        array = parse_sbatch_job_id(submitted.out);
      } catch (const std::exception&) {
        array.clear();
      }
    }
    if (submitted.timed_out || (submitted.status == 0 && array.empty())) {
      // sbatch may have been taken without its answer reaching here: the runs keep their batch marker, and
      // the next polls find the array by its name (adopt) or, when Slurm has none, queue them again.
      std::cerr << "ballast serve: job " << job_id << ": sbatch gave no job id (" << submitted.message()
                << "); looking for the batch by its name\n";
      return;
    }
    if (!array.empty()) {
      // A database error here leaves the markers, which the next polls adopt the same way.
      for (std::size_t k = 0; k < runs.size(); ++k) {
        store_.set_executor_task(runs[k].id, array + "_" + std::to_string(k / per_task));
      }
      sbatch_failures_.erase(job_id);
      std::cerr << "ballast serve: job " << job_id << ": " << runs.size() << " run(s) sent to Slurm as array " << array
                << " (" << task_count << " task(s), " << settings_.max_tasks << " at once)\n";
      return;
    }
    sbatch_error = "sbatch: " + submitted.message();
  }
  // Not submitted: back to the queue for the next round, or failed with sbatch's words once it keeps refusing.
  const int failures = ++sbatch_failures_[job_id];
  std::cerr << "ballast serve: job " << job_id << ": " << sbatch_error << " (attempt " << failures << " of "
            << kSbatchAttempts << ")\n";
  for (const RunRow& run : runs) {
    if (failures >= kSbatchAttempts) {
      record_(run, failed_outcome("the run could not be sent to Slurm: " + sbatch_error));
    } else {
      store_.requeue_after_task_end(run.id, false);
    }
  }
  if (failures >= kSbatchAttempts) sbatch_failures_.erase(job_id);
  next_submit_ = std::chrono::steady_clock::now() + kSbatchRetryDelay;
}

std::string SlurmExecutor::adopt(const RunRow& run, const std::map<std::string, SlurmTask>& queue) {
  // A batch whose sbatch answer the service did not live to store: its tasks carry the batch's name.
  const std::string name = kJobNamePrefix + token_of(run.executor_task);
  std::string array;
  for (const auto& [id, task] : queue) {
    if (task.name == name) array = id.substr(0, id.find('_'));
  }
  if (array.empty()) return "";
  // The run's task is the line of the batch's runs file that names it, read as the tasks read it.
  const fs::path runs_file = batch_folder(token_of(run.executor_task)) / "runs.txt";
  for (int index = 0;; ++index) {
    std::vector<std::int64_t> ids;
    try {
      ids = task_run_ids(runs_file, index);
    } catch (const std::runtime_error&) {
      return "";  // past the last line (or no file): not in this batch
    }
    if (std::find(ids.begin(), ids.end(), run.id) != ids.end()) {
      const std::string task = array + "_" + std::to_string(index);
      store_.set_executor_task(run.id, task);
      return task;
    }
  }
}

void SlurmExecutor::follow(const RunRow& run, const std::map<std::string, SlurmTask>& queue, bool started) {
  std::string task = run.executor_task;
  if (is_batch_marker(task)) task = adopt(run, queue);
  std::string unreadable;
  try {
    if (const auto outcome = read_run_outcome(settings_.data_dir, run.id)) {
      gone_since_.erase(run.id);
      const auto& [result, version] = *outcome;
      record_(run, version == engine_version_
                       ? result
                       : failed_outcome("the run was made by engine " + version + " but the service is " +
                                        engine_version_ + ": every compute node must run the service's own " +
                                        "ballast build, at the same path"));
      return;
    }
  } catch (const std::invalid_argument& error) {
    unreadable = std::string("its outcome file is damaged: ") + error.what();
  }
  const auto alive = task.empty() ? queue.end() : queue.find(task);
  const auto job = store_.job(run.job_id);
  if (!job || job->state == JobState::Cancelled) {
    if (alive != queue.end()) {
      run_command({"scancel", task});  // a cancel the service did not live to send
      return;
    }
    discard_checkpoint(settings_.data_dir, run.id);
    RunOutcome cancelled;
    cancelled.state = RunState::Cancelled;
    cancelled.error = "cancelled";
    record_(run, cancelled);
    return;
  }
  if (task.empty()) {
    // Claimed, but sbatch never took it (the service died in between): it has not run, so it has not failed.
    store_.requeue_after_task_end(run.id, false);
    return;
  }
  if (alive != queue.end() && !unreadable.empty()) {
    // A task alive beside a damaged outcome: end it before the run goes anywhere else, never two at once.
    run_command({"scancel", task});
    return;
  }
  if (alive != queue.end()) {
    RunningRun view;
    view.run_id = run.id;
    view.job_id = run.job_id;
    view.progress.phase = "pending";
    view.slurm = TaskPlacement{task, alive->second.state, alive->second.node, alive->second.reason};
    if (const auto progress = read_run_progress(settings_.data_dir, run.id)) view.progress = progress->progress;
    std::lock_guard lock(mutex_);
    running_[run.id] = view;
    return;
  }
  RunRow gone = run;
  gone.executor_task = task;
  end_gone_task(gone, unreadable, started);
}

void SlurmExecutor::end_gone_task(const RunRow& run, const std::string& failure, bool started) {
  std::optional<SlurmTask> final_state;
  const CommandResult shown = run_command({"scontrol", "-o", "show", "job", run.executor_task});
  if (shown.status == 0) {
    final_state = parse_scontrol_job(shown.out);
  } else if (shown.message().find("Invalid job id") == std::string::npos) {
    return;  // the controller did not answer: nothing can be told until it does
  }
  // Alive after all (squeue's snapshot missed it, or it is being requeued): the next poll sees it.
  if (final_state && is_active_state(final_state->state)) return;
  // A finished task's outcome may not be visible yet on this node (an NFS client caches the folder for up
  // to a minute): listing the folder revalidates it, and a clean end waits that long before it counts.
  if (final_state && final_state->state == "COMPLETED" && failure.empty()) {
    std::error_code ignored;
    for (auto it = fs::directory_iterator(run_folder(settings_.data_dir, run.id), ignored);
         it != fs::directory_iterator(); it.increment(ignored)) {
    }
    const auto now = std::chrono::steady_clock::now();
    const auto first = gone_since_.emplace(run.id, now).first->second;
    if (now - first < kOutcomeGrace) return;
  }
  gone_since_.erase(run.id);
  if (!started) {
    // The task ended before it reached this run (a time limit, a scancel, a failure in an earlier run of
    // its line): it has not run, so it has not failed.
    std::cerr << "ballast serve: run " << run.id << ": its Slurm task " << run.executor_task
              << " ended before reaching it; queued again\n";
    store_.requeue_after_task_end(run.id, false);
    return;
  }
  const std::string log = file_tail(task_log(run.executor_task).string(), 5);
  GoneTaskDecision decision = decide_gone_task(final_state, fresh_checkpoint(settings_.data_dir, run.id),
                                               static_cast<int>(run.task_failures), options_.max_failures, log);
  if (!failure.empty()) decision.error = failure + "; " + decision.error;
  if (decision.requeue) {
    std::cerr << "ballast serve: run " << run.id << ": " << decision.error << "; queued again\n";
    store_.requeue_after_task_end(run.id, decision.count_failure);
    return;
  }
  discard_checkpoint(settings_.data_dir, run.id);
  record_(run, failed_outcome(decision.error));
}

void SlurmExecutor::cancel_runs(const std::vector<std::int64_t>& run_ids) {
  std::vector<std::string> args = {"scancel"};
  for (std::int64_t id : run_ids) {
    const auto run = store_.run(id);
    if (!run || run->executor_task.empty()) continue;
    if (is_batch_marker(run->executor_task)) {
      run_command({"scancel", "--name=" + std::string(kJobNamePrefix) + token_of(run->executor_task)});
    } else {
      args.push_back(run->executor_task);
    }
  }
  if (args.size() == 1) return;
  const CommandResult cancelled = run_command(args);
  if (cancelled.status != 0) std::cerr << "ballast serve: scancel: " << cancelled.message() << "\n";
}

void SlurmExecutor::cancel_leftover_tasks(Store& store) {
  const std::vector<RunRow> held = store.runs_in_executor();
  if (held.empty()) return;
  std::vector<std::string> args = {"scancel"};
  for (const RunRow& run : held) {
    if (is_batch_marker(run.executor_task)) {
      run_command({"scancel", "--name=" + std::string(kJobNamePrefix) + token_of(run.executor_task)});
    } else {
      args.push_back(run.executor_task);
    }
  }
  std::cerr << "ballast serve: " << held.size() << " run(s) were in Slurm tasks of an earlier --executor slurm; "
            << "they are cancelled there and run here\n";
  if (args.size() > 1) {
    const CommandResult cancelled = run_command(args);
    if (cancelled.status != 0) std::cerr << "ballast serve: scancel: " << cancelled.message() << "\n";
  }
  // A dying task may still write its run's checkpoint: the local workers take the runs once Slurm has let
  // go of them (or after a minute, said so).
  const std::set<std::string> ids(args.begin() + 1, args.end());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!ids.empty()) {
    const CommandResult queue = run_command({"squeue", "-h", "-a", "-r", "-u", user_id(), "-o", kSqueueFormat});
    if (queue.status != 0) break;  // no Slurm to ask: nothing more to wait for
    bool alive = false;
    for (const auto& [id, task] : parse_squeue(queue.out)) alive = alive || ids.count(id) > 0;
    if (!alive) break;
    if (std::chrono::steady_clock::now() > deadline) {
      std::cerr << "ballast serve: the cancelled Slurm tasks are still there after a minute; going on\n";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

std::vector<RunningRun> SlurmExecutor::running(std::int64_t job_id) const {
  std::lock_guard lock(mutex_);
  std::vector<RunningRun> out;
  for (const auto& [id, run] : running_) {
    if (run.job_id == job_id) out.push_back(run);
  }
  return out;
}

}  // namespace ballast::jobs

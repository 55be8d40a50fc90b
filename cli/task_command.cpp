// `ballast task`: one array task of the Slurm executor (jobs/run_task.hpp), started by the batch script the
// service writes. SIGTERM (scancel, the time limit) stops the run under way within a step; its checkpoint
// stays for the attempt that resumes it.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/service_commands.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "jobs/run_task.hpp"

namespace ballast::cli {

namespace {

std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) { stop_requested = true; }

std::string host_name() {
  char name[256] = {};
  return ::gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("unknown");
}

}  // namespace

int task_command(const std::vector<std::string>& args) {
  jobs::TaskOptions options;
  std::string runs_file;
  int index = -1;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (i + 1 == args.size()) throw UsageError("task: " + a + " needs a value (or is not an option)");
    const std::string& v = args[++i];
    if (a == "--data") {
      options.data_dir = v;
    } else if (a == "--runs-file") {
      runs_file = v;
    } else if (a == "--index") {
      index = parse_whole("--index", v, 0, 100000000);
    } else if (a == "--threads") {
      options.threads = parse_whole("--threads", v, 1, 256);
    } else if (a == "--checkpoint-interval") {
      options.checkpoint_interval = parse_number("--checkpoint-interval", v);
    } else {
      throw UsageError("task: unknown option '" + a + "'");
    }
  }
  if (options.data_dir.empty()) throw UsageError("task: --data DIR is required");
  if (runs_file.empty()) throw UsageError("task: --runs-file FILE is required");
  if (index < 0) {
    const char* array_index = std::getenv("SLURM_ARRAY_TASK_ID");
    if (!array_index) throw UsageError("task: give --index N, or run as a Slurm array task (SLURM_ARRAY_TASK_ID)");
    index = parse_whole("SLURM_ARRAY_TASK_ID", array_index, 0, 100000000);
  }
  struct sigaction action = {};
  action.sa_handler = request_stop;
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGINT, &action, nullptr);
  options.run_ids = jobs::task_run_ids(runs_file, index);
  options.stop = &stop_requested;
  options.host = host_name();
  options.engine_version = engine::engine_version();
  try {
    jobs::run_task(options);
  } catch (const engine::RunCancelled&) {
    std::cerr << "ballast task: stopped by a signal; the run under way keeps its checkpoint\n";
    return 128 + SIGTERM;
  }
  return kExitOk;
}

}  // namespace ballast::cli

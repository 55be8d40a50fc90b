// `ballast serve`: the job service on one SQLite file. Signals are blocked before any thread starts and
// taken by sigwait in this thread, which then stops the server and the workers: cpp-httplib's stop() is not
// safe from a signal handler.
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/service_commands.hpp"
#include "jobs/service.hpp"
#include "server/api_server.hpp"

namespace ballast::cli {

namespace {

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

}  // namespace

int serve_command(const std::vector<std::string>& args) {
  jobs::ServiceOptions options;
  server::ApiOptions api_options;
  api_options.web_dir = BALLAST_WEB_DIR;  // the source tree's web/, where scripts/setup put plotly
  bool web_given = false;
  std::string host = "127.0.0.1";
  std::string token_file;
  int port = 8080;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--token-reads") {
      api_options.token_for_reads = true;
      continue;
    }
    if (a == "--read-only") {
      options.read_only = true;
      continue;
    }
    if (i + 1 == args.size()) throw UsageError("serve: " + a + " needs a value (or is not an option)");
    const std::string& v = args[++i];
    if (a == "--db") {
      options.database = v;
    } else if (a == "--data") {
      options.data_dir = v;
    } else if (a == "--web") {
      api_options.web_dir = v;
      web_given = true;
    } else if (a == "--host") {
      host = v;
    } else if (a == "--port") {
      port = parse_whole("--port", v, 0, 65535);
    } else if (a == "--workers") {
      options.workers = parse_whole("--workers", v, 0, 256);
    } else if (a == "--threads-per-run") {
      options.threads_per_run = parse_whole("--threads-per-run", v, 0, 256);
    } else if (a == "--worker-nice") {
      options.worker_nice = parse_whole("--worker-nice", v, 0, 19);
    } else if (a == "--token-file") {
      token_file = v;
    } else if (a == "--checkpoint-interval") {
      options.checkpoint_interval = parse_number("--checkpoint-interval", v);
    } else if (a == "--executor") {
      if (v != "local" && v != "slurm") throw UsageError("serve: --executor: '" + v + "' must be local or slurm");
      options.executor = v;
    } else if (a == "--slurm-partition") {
      options.slurm.partition = v;
    } else if (a == "--slurm-time") {
      options.slurm.time_limit = v;
    } else if (a == "--slurm-runs-per-task") {
      options.slurm.runs_per_task = parse_whole("--slurm-runs-per-task", v, 1, 10000);
    } else if (a == "--slurm-max-failures") {
      options.slurm.max_failures = parse_whole("--slurm-max-failures", v, 1, 100);
    } else if (a == "--sbatch-option") {
      if (v.rfind("--", 0) != 0) throw UsageError("serve: --sbatch-option: '" + v + "' must be one sbatch option, --NAME=VALUE");
      options.slurm.sbatch_options.push_back(v);
    } else if (a == "--slurm-poll") {
      options.slurm.poll_interval = parse_number("--slurm-poll", v);
      if (options.slurm.poll_interval < 0.05 || options.slurm.poll_interval > 600)
        throw UsageError("serve: --slurm-poll: '" + v + "' must be from 0.05 to 600 s");
    } else if (a == "--max-queued-jobs") {
      options.max_unfinished_jobs = parse_whole("--max-queued-jobs", v, 1, 1000000);
    } else {
      throw UsageError("serve: unknown option '" + a + "'");
    }
  }
  if (!token_file.empty()) api_options.token = read_token_file(token_file, "serve");
  // Off the machine, anyone who can reach the port could queue hours of DEM runs: writes need a token there.
  if (!is_loopback(host) && api_options.token.empty()) {
    throw UsageError("serve: --host " + host + " reaches beyond this machine: give --token-file FILE, whose token "
                     "every write must then carry (and put TLS in front: the token travels in clear)");
  }
  if (api_options.token_for_reads && api_options.token.empty())
    throw UsageError("serve: --token-reads needs --token-file");
  const bool slurm_option_given = !options.slurm.partition.empty() || !options.slurm.time_limit.empty() ||
                                  !options.slurm.sbatch_options.empty() || options.slurm.runs_per_task != 1;
  if (slurm_option_given && options.executor != "slurm")
    throw UsageError("serve: the --slurm-* and --sbatch-option options need --executor slurm");
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  // A file-size limit (ulimit -f, a quota) must fail the write that crosses it, with a reason the request
  // or run reports, not kill the server: SIGXFSZ's default action is to end the process.
  ::signal(SIGXFSZ, SIG_IGN);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  jobs::Service service(options);
  api_options.data_dir = options.data_dir;
  if (!api_options.web_dir.empty() && !std::filesystem::is_directory(api_options.web_dir)) {
    if (web_given) throw UsageError("serve: --web: '" + api_options.web_dir + "' is not a folder (\"\" serves no page)");
    std::cerr << "warning: serve: the web page's folder " << api_options.web_dir
              << " is not there; serving the API only (--web DIR names another)\n";
    api_options.web_dir.clear();
  }
  server::ApiServer api(service, api_options);
  const int bound = api.bind(host, port);
  if (bound < 0) {
    std::cerr << "error: serve: cannot listen on " << host << ":" << port << "\n";
    return kExitFailure;
  }
  try {
    service.start();
  } catch (const std::runtime_error& error) {
    std::cerr << "error: serve: " << error.what() << "\n";
    return kExitFailure;
  }
  std::thread http([&] { api.listen(); });
  // Tests and scripts read this line for the port (with --port 0 the system picks a free one).
  std::cerr << "ballast serve: listening on http://" << host << ":" << bound << " (database " << options.database
            << ", data " << options.data_dir
            << ", web " << (api_options.web_dir.empty() ? "none" : api_options.web_dir) << ", ";
  if (service.read_only()) {
    std::cerr << "read-only: no workers)" << std::endl;
  } else {
    std::cerr << options.workers
              << (options.executor == "slurm" ? " Slurm tasks at once per array, each of " : " workers of ")
              << service.threads_per_run() << " engine thread(s))" << std::endl;
  }
  int received = 0;
  sigwait(&signals, &received);
  std::cerr << "ballast serve: signal " << received << ", stopping (running runs go back to the queue)" << std::endl;
  api.stop();
  http.join();
  service.stop();
  return kExitOk;
}

}  // namespace ballast::cli

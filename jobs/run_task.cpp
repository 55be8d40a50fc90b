#include "jobs/run_task.hpp"

#include <chrono>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"
#include "jobs/lateral_runner.hpp"
#include "jobs/run_files.hpp"

namespace ballast::jobs {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// s of wall time between rewrites of a progress file (and at each change of phase): the service polls it.
constexpr double kProgressInterval = 2.0;
}  // namespace

std::vector<std::int64_t> task_run_ids(const fs::path& runs_file, int index) {
  std::ifstream in(runs_file);
  if (!in) throw std::runtime_error("cannot read the runs file " + runs_file.string());
  std::string line;
  for (int i = 0; i <= index; ++i) {
    if (!std::getline(in, line)) {
      throw std::runtime_error(runs_file.string() + " has no line " + std::to_string(index + 1) + " (task " +
                               std::to_string(index) + ")");
    }
  }
  std::istringstream words(line);
  std::vector<std::int64_t> ids;
  std::string word;
  while (words >> word) {
    std::size_t used = 0;
    long long id = 0;
    try {
      id = std::stoll(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || id <= 0) {
      throw std::runtime_error(runs_file.string() + " line " + std::to_string(index + 1) + ": '" + word +
                               "' is not a run id");
    }
    ids.push_back(id);
  }
  if (ids.empty()) throw std::runtime_error(runs_file.string() + " line " + std::to_string(index + 1) + " names no run");
  return ids;
}

void run_task(const TaskOptions& options) {
  for (std::int64_t run_id : options.run_ids) {
    try {
      if (read_run_outcome(options.data_dir, run_id)) continue;
    } catch (const std::invalid_argument&) {
      // A damaged outcome is no outcome: the run is made again and writes a whole one.
    }
    // A run whose input cannot be read fails alone, with the reason; the task goes on with its line.
    json config;
    try {
      std::ifstream in(run_input_file(options.data_dir, run_id));
      if (!in) throw std::runtime_error("cannot read " + run_input_file(options.data_dir, run_id).string());
      config = json::parse(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
    } catch (const std::exception& error) {
      RunOutcome failed;
      failed.state = RunState::Failed;
      failed.error = std::string("the task could not read the run's input: ") + error.what();
      write_run_outcome(options.data_dir, run_id, failed, options.engine_version);
      continue;
    }
    auto last_write = std::chrono::steady_clock::now() - std::chrono::hours(1);
    std::string last_phase;
    const auto progress = [&](const RunProgress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (p.phase == last_phase && std::chrono::duration<double>(now - last_write).count() < kProgressInterval) return;
      last_write = now;
      last_phase = p.phase;
      try {
        write_run_progress(options.data_dir, run_id, {p, options.host, utc_now()});
      } catch (const std::exception&) {
        // Progress is advisory: a full disk shows in the outcome's write, which matters.
      }
    };
    // As in the service's workers: whatever stops the run but a cancel (thrown) is a failed outcome.
    const RunOutcome outcome = run_test(config, options.data_dir, run_id, options.stop, progress,
                                        ReposeRunSettings{options.threads, options.checkpoint_interval});
    write_run_outcome(options.data_dir, run_id, outcome, options.engine_version);
  }
}

}  // namespace ballast::jobs

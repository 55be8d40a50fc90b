// The one-node Slurm cluster that the Slurm executor's tests run on (scripts/slurm-local): it starts as the
// calling user with everything in one folder and its own munged authenticating the daemons and commands,
// runs a job array with a limit on the tasks in flight (what the executor submits: `sbatch --parsable
// --array=0-N%W`), and stops by its daemons' PIDs, leaving none behind.
#include <signal.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "jobs_test_support.hpp"

namespace fs = std::filesystem;

namespace {

// Runs a shell command; its standard output and exit status.
std::pair<std::string, int> shell(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  const int status = ::pclose(pipe);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int pid_in(const fs::path& file) { return std::stoi(read_file(file)); }

}  // namespace

TEST_CASE("a one-node Slurm starts, runs a job array of ballast tasks two at a time, and stops by its PIDs",
          "[jobs][slurm]") {
  ballast::test::ServiceDir dir("slurm-local");
  const std::string script = std::string(BALLAST_SOURCE_DIR) + "/scripts/slurm-local";
  const std::string cluster = (dir.path / "cluster").string();
  const auto [started, start_status] = shell(script + " start " + cluster + " 2>&1");
  INFO(started);
  REQUIRE(start_status == 0);
  const int controller = pid_in(dir.path / "cluster" / "slurmctld.pid");
  const int node = pid_in(dir.path / "cluster" / "slurmd.pid");
  const int munge = pid_in(dir.path / "cluster" / "munged.pid");
  CHECK(::kill(controller, 0) == 0);
  CHECK(::kill(node, 0) == 0);
  CHECK(::kill(munge, 0) == 0);

  const std::string env = "SLURM_CONF=" + cluster + "/slurm.conf ";
  const std::string out = (dir.path / "task-%a.txt").string();
  const auto [job, submit_status] =
      shell(env + "sbatch --parsable --array=0-3%2 -o " + out + " --wrap '" + BALLAST_EXE + " version'");
  REQUIRE(submit_status == 0);
  const std::string id = job.substr(0, job.find_first_not_of("0123456789"));
  REQUIRE_FALSE(id.empty());
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until && !shell(env + "squeue -h -j " + id).first.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (int task = 0; task < 4; ++task) {
    const std::string printed = read_file(dir.path / ("task-" + std::to_string(task) + ".txt"));
    INFO("task " << task << " printed: " << printed);
    CHECK(printed.find("0.1.0+") != std::string::npos);
  }

  REQUIRE(shell(script + " stop " + cluster).second == 0);
  CHECK(::kill(controller, 0) != 0);  // gone, not merely stopping
  CHECK(::kill(node, 0) != 0);
  CHECK(::kill(munge, 0) != 0);
  CHECK_FALSE(fs::exists(dir.path / "cluster" / "slurmctld.pid"));
}

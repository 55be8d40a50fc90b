// The Slurm executor end to end on the one-node Slurm of scripts/slurm-local, started by the test and
// stopped by its PIDs: a tiny calibration through `ballast serve --executor slurm` must give the very
// surface, optimum and verification of the worker threads, although one of its array tasks is scancelled
// from outside (the run is made again) and the service is SIGKILLed in the middle of the design stage and
// started again on the same database (it finds its tasks again, runs no finished run twice, and keeps
// every finished run's time).
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>

#include "calibration_helpers.hpp"
#include "jobs/store.hpp"
#include "server_process.hpp"

using namespace ballast;
using namespace ballast::test;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// The one-node cluster for the test's life; SLURM_CONF points the server (a child) and scancel at it.
struct LocalSlurm {
  fs::path dir;
  explicit LocalSlurm(fs::path folder) : dir(std::move(folder)) {
    const std::string log = (dir.parent_path() / "slurm-local.log").string();
    if (run_shell(script() + " start " + dir.string() + " > " + log + " 2>&1") != 0) {
      std::ifstream in(log);
      FAIL("scripts/slurm-local did not start: " << std::string(std::istreambuf_iterator<char>(in), {}));
    }
    ::setenv("SLURM_CONF", (dir / "slurm.conf").c_str(), 1);
  }
  ~LocalSlurm() {
    run_shell(script() + " stop " + dir.string());
    ::unsetenv("SLURM_CONF");
  }
  static std::string script() { return std::string(BALLAST_SOURCE_DIR) + "/scripts/slurm-local"; }
};

// `value` without its "run_id" members, at any depth.
json without_run_ids(json value) {
  if (value.is_object()) {
    value.erase("run_id");
    for (auto& [key, member] : value.items()) member = without_run_ids(member);
  } else if (value.is_array()) {
    for (json& element : value) element = without_run_ids(element);
  }
  return value;
}

}  // namespace

TEST_CASE("a calibration on Slurm gives the worker threads' surface through a scancel and a restart",
          "[e2e][slurm]") {
  double local_wall = 0.0;
  const json reference = uninterrupted_calibration("slurm-reference", &local_wall);

  ServiceDir dir("slurm-executor");
  LocalSlurm slurm(dir.path / "cluster");
  const std::vector<std::string> options = {"--executor", "slurm", "--slurm-poll", "0.2"};
  std::int64_t scancelled_run = 0;
  std::map<std::int64_t, std::string> finished_before;
  {
    ServerProcess server(dir.db(), dir.data(), (dir.path / "serve-1.log").string(), 2, options);
    httplib::Client c("127.0.0.1", server.port());
    CHECK(get(c, "/api/v1/health").at("executor") == "slurm");
    REQUIRE(c.Post("/api/v1/jobs", small_calibration().dump(), "application/json")->status == 201);
    // The first task seen running on the node is cancelled from outside, as an operator or a pre-emption would.
    std::string task;
    const bool seen_running = wait_for([&] {
      const json job = get(c, "/api/v1/jobs/1");  // named: a loop over a temporary's member dangles
      for (const json& r : job.at("progress").at("running")) {
        if (r.contains("slurm") && r.at("slurm").at("state") == "RUNNING") {
          task = r.at("slurm").at("task");
          scancelled_run = r.at("run_id");
          return true;
        }
      }
      return false;
    }, 120);
    if (!seen_running) FAIL("no task ran on the node within 120 s; the server said: " << server.log_text());
    REQUIRE(run_shell("scancel " + task) == 0);
    // Then the service dies with the design stage part done.
    REQUIRE(wait_for([&] { return finished_runs(dir.db()).size() >= 4; }, 600));
    server.stop(SIGKILL);
    finished_before = finished_runs(dir.db());
    INFO(server.log_text());
  }
  ServerProcess server(dir.db(), dir.data(), (dir.path / "serve-2.log").string(), 2, options);
  httplib::Client c("127.0.0.1", server.port());
  REQUIRE(wait_for([&] { return final_state(get(c, "/api/v1/jobs/1").at("state")); }, 600));
  INFO(server.log_text());
  const json on_slurm = comparable(c);
  CHECK(on_slurm.at("state") == "succeeded");
  CHECK(on_slurm.at("result") == reference.at("result"));
  CHECK(on_slurm.at("surface") == reference.at("surface"));

  const std::map<std::int64_t, std::string> finished_after = finished_runs(dir.db());
  for (const auto& [id, at] : finished_before) CHECK(finished_after.at(id) == at);
  const json runs = get(c, "/api/v1/jobs/1/runs");
  for (const json& r : runs.at("runs")) {
    INFO("run " << r.at("id") << ": " << r.dump());
    CHECK(r.at("state") == "succeeded");
    CHECK(r.at("slurm_task").is_string());
    // Made once, or once more for the scancel: a restart neither lost a task nor sent one twice.
    const int failures = r.at("task_failures");
    CHECK(failures == (r.at("id") == scancelled_run ? 1 : 0));
    CHECK(r.at("attempts") == 1 + failures);
  }
  const json job = get(c, "/api/v1/jobs/1");
  std::cout << "slurm executor: tiny calibration " << seconds_between(job.at("created_at"), job.at("finished_at"))
            << " s on Slurm (with a scancel and a restart) against " << local_wall << " s on worker threads\n";
  server.stop(SIGTERM);

  // Four short runs to a task, and a second job cancelled by request while its tasks run: its tasks leave
  // the cluster, its runs are cancelled, and the first job's surface is still the worker threads'.
  ServiceDir packed("slurm-packed");
  std::vector<std::string> packing = options;
  packing.insert(packing.end(), {"--slurm-runs-per-task", "4"});
  ServerProcess second(packed.db(), packed.data(), (packed.path / "serve.log").string(), 2, packing);
  httplib::Client c2("127.0.0.1", second.port());
  REQUIRE(c2.Post("/api/v1/jobs", small_calibration().dump(), "application/json")->status == 201);
  json doomed = small_calibration();
  doomed["priority"] = 10;
  REQUIRE(c2.Post("/api/v1/jobs", doomed.dump(), "application/json")->status == 201);
  REQUIRE(wait_for([&] {
    const json job2 = get(c2, "/api/v1/jobs/2");
    for (const json& r : job2.at("progress").at("running")) {
      if (r.contains("slurm") && r.at("slurm").at("state") == "RUNNING") return true;
    }
    return false;
  }, 120));
  REQUIRE(c2.Post("/api/v1/jobs/2/cancel", "", "application/json")->status == 200);
  REQUIRE(wait_for([&] {
    const json runs2 = get(c2, "/api/v1/jobs/2/runs");
    for (const json& r : runs2.at("runs")) {
      if (r.at("state") != "cancelled") return false;
    }
    return true;
  }, 60));
  REQUIRE(wait_for([&] { return final_state(get(c2, "/api/v1/jobs/1").at("state")); }, 600));
  INFO(second.log_text());
  // The cancelled job took run ids 10-18, so job 1's verification runs are 19-20 here, 10-11 there.
  const json packed_result = without_run_ids(comparable(c2));
  const json reference_result = without_run_ids(reference);
  CHECK(packed_result.at("result") == reference_result.at("result"));
  CHECK(packed_result.at("surface") == reference_result.at("surface"));
  // Job 1's nine design runs went out as three tasks of four, four and one runs.
  std::set<std::string> design_tasks;
  const json runs1 = get(c2, "/api/v1/jobs/1/runs");
  for (const json& r : runs1.at("runs")) {
    if (r.at("stage") == "design") design_tasks.insert(r.at("slurm_task").get<std::string>());
  }
  CHECK(design_tasks.size() == 3);
  // Nothing of the cancelled job is left on the cluster.
  const json runs2 = get(c2, "/api/v1/jobs/2/runs");
  std::set<std::string> tasks2;
  for (const json& r : runs2.at("runs")) {
    if (r.at("slurm_task").is_string()) tasks2.insert(r.at("slurm_task").get<std::string>());
  }
  REQUIRE_FALSE(tasks2.empty());
  CHECK(wait_for([&] {
    const std::string listing = (packed.path / "squeue.txt").string();
    run_shell("squeue -h -r -t PENDING,RUNNING,COMPLETING -o %i > " + listing);
    std::ifstream in(listing);
    std::string id;
    while (in >> id) {
      if (tasks2.count(id)) return false;
    }
    return true;
  }, 30));
}

TEST_CASE("a Slurm task that hits its time limit resumes from its checkpoint, or fails at once without one",
          "[e2e][slurm]") {
  // A run of about two minutes of wall time (a slow lift) against Slurm's shortest limit, one minute, which
  // slurmctld enforces every 30 s or so: two services on one cluster, one writing checkpoints every 5 s, the
  // other none.
  ServiceDir dir("slurm-timeout");
  LocalSlurm slurm(dir.path / "cluster");
  json request = job_data("tiny_repose_job.json");
  request["repose"]["cylinder"]["lift_speed"] = 0.0004;
  const std::vector<std::string> limited = {"--executor", "slurm", "--slurm-poll", "0.5", "--slurm-time", "1"};
  std::vector<std::string> with_checkpoints = limited, without = limited;
  with_checkpoints.insert(with_checkpoints.end(), {"--checkpoint-interval", "5"});
  without.insert(without.end(), {"--checkpoint-interval", "-1"});
  ServerProcess resumed(dir.db(), dir.data(), (dir.path / "serve-1.log").string(), 1, with_checkpoints);
  ServerProcess failed((dir.path / "other.db").string(), (dir.path / "other-data").string(),
                       (dir.path / "serve-2.log").string(), 1, without);
  httplib::Client c1("127.0.0.1", resumed.port()), c2("127.0.0.1", failed.port());
  REQUIRE(c1.Post("/api/v1/jobs", request.dump(), "application/json")->status == 201);
  REQUIRE(c2.Post("/api/v1/jobs", request.dump(), "application/json")->status == 201);
  REQUIRE(wait_for([&] { return final_state(get(c2, "/api/v1/jobs/1").at("state")); }, 600));
  REQUIRE(wait_for([&] { return final_state(get(c1, "/api/v1/jobs/1").at("state")); }, 900));
  INFO(resumed.log_text() << failed.log_text());

  const json run1 = get(c1, "/api/v1/runs/1");
  CHECK(run1.at("state") == "succeeded");
  CHECK(run1.at("attempts").get<int>() >= 2);  // timed out at least once
  CHECK(run1.at("task_failures") == 0);        // which is not a failure
  CHECK(run1.at("result").at("checkpoint_resumes").get<int>() >= 1);

  const json run2 = get(c2, "/api/v1/runs/1");
  CHECK(run2.at("state") == "failed");
  CHECK(run2.at("attempts") == 1);
  CHECK_THAT(run2.at("error").get<std::string>(),
             Catch::Contains("time limit before it wrote a checkpoint") && Catch::Contains("--slurm-time"));
  CHECK(get(c2, "/api/v1/jobs/1").at("state") == "failed");
}

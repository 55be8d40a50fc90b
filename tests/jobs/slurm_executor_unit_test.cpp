// The Slurm executor's parts that need no cluster: reading squeue, scontrol and sbatch as Slurm 22.05
// prints them (the samples below were printed by the one-node Slurm of scripts/slurm-local), the rule for a
// task that vanished without a result, the outcome file a task hands the service (every bit of every
// double kept), the runs file of a batch, and the store's claim of a stage's runs for one array.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "jobs/run_files.hpp"
#include "jobs/run_task.hpp"
#include "jobs/slurm.hpp"
#include "jobs/slurm_executor.hpp"
#include "jobs/store.hpp"
#include "jobs_test_support.hpp"

using namespace ballast::jobs;
using ballast::test::ServiceDir;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

RunPlan plan(const std::string& stage, std::int64_t seed) {
  return {stage, R"({"restitution":0.7})", seed, R"({"seed":1})", "{}"};
}

}  // namespace

TEST_CASE("squeue's lines become one task each, a folded pending range unfolded", "[jobs][slurm]") {
  const std::string out =
      "19_[1-3,7%1]|wrap|PENDING||JobArrayTaskLimit\n"
      "19_0|ballast-tok|RUNNING|vm|None\n"
      "20|plain|PENDING|(null)|Priority\n"
      "garbage line\n";
  const auto tasks = parse_squeue(out);
  REQUIRE(tasks.size() == 6);
  CHECK(tasks.at("19_0").state == "RUNNING");
  CHECK(tasks.at("19_0").node == "vm");
  CHECK(tasks.at("19_0").reason.empty());
  CHECK(tasks.at("19_0").name == "ballast-tok");
  for (const char* id : {"19_1", "19_2", "19_3", "19_7"}) {
    CHECK(tasks.at(id).state == "PENDING");
    CHECK(tasks.at(id).reason == "JobArrayTaskLimit");
  }
  CHECK(tasks.count("19_4") == 0);
  CHECK(tasks.at("20").node.empty());
}

TEST_CASE("scontrol's one-line record gives the array task, its final state and node", "[jobs][slurm]") {
  const std::string out =
      "JobId=17 ArrayJobId=17 ArrayTaskId=1 ArrayTaskThrottle=2 JobName=ballast-5439-1797913921991-42 "
      "UserId=root(0) GroupId=root(0) MCS_label=N/A Priority=4294900751 Nice=1000 Account=(null) QOS=(null) "
      "JobState=TIMEOUT Reason=TimeLimit Dependency=(null) Requeue=1 Restarts=0 BatchFlag=1 NodeList=vm "
      "BatchHost=vm\n";
  const auto task = parse_scontrol_job(out);
  REQUIRE(task);
  CHECK(task->id == "17_1");
  CHECK(task->state == "TIMEOUT");
  CHECK(task->reason == "TimeLimit");
  CHECK(task->node == "vm");
  CHECK_FALSE(parse_scontrol_job("slurm_load_jobs error: Invalid job id specified\n"));
  CHECK(parse_sbatch_job_id("123\n") == "123");
  CHECK(parse_sbatch_job_id("123;cluster\n") == "123");
  CHECK_THROWS_WITH(parse_sbatch_job_id("sbatch: error: invalid partition"), Catch::Contains("no job id"));
}

TEST_CASE("a vanished task: a time limit resumes from a fresh checkpoint, a failure is retried to the limit",
          "[jobs][slurm]") {
  const SlurmTask timeout{"5_0", "ballast-x", "TIMEOUT", "vm", "TimeLimit"};
  GoneTaskDecision d = decide_gone_task(timeout, true, 2, 3, "");
  CHECK(d.requeue);
  CHECK_FALSE(d.count_failure);  // a resumed time limit is progress, not a failure
  d = decide_gone_task(timeout, false, 0, 3, "step 12");
  CHECK_FALSE(d.requeue);  // it would time out again from the start
  CHECK_THAT(d.error, Catch::Contains("--slurm-time") && Catch::Contains("step 12"));

  const SlurmTask node_fail{"5_1", "ballast-x", "NODE_FAIL", "vm", ""};
  d = decide_gone_task(node_fail, false, 0, 3, "");
  CHECK(d.requeue);
  CHECK(d.count_failure);
  d = decide_gone_task(node_fail, false, 2, 3, "killed | oom");
  CHECK_FALSE(d.requeue);
  CHECK_THAT(d.error, Catch::Contains("NODE_FAIL") && Catch::Contains("3 time(s) of 3") &&
                          Catch::Contains("killed | oom"));
  // Slurm no longer knows the task (purged): a failure like any other.
  d = decide_gone_task(std::nullopt, true, 0, 3, "");
  CHECK(d.requeue);
  CHECK(d.count_failure);
  CHECK_THAT(d.error, Catch::Contains("no longer knows"));
}

TEST_CASE("an outcome file keeps every bit, directions without a measurement as null", "[jobs][slurm]") {
  RunOutcome o;
  o.state = RunState::Succeeded;
  o.wall_time = 12.345678901234567;
  o.heap = true;
  o.angle_deg = 36.75069172130518;
  o.slope_fit_angle_deg = 0.1 + 0.2;
  o.apex_height = 0.2777306761189131;
  o.base_radii = {0.3852812910301419, 1.0 / 3.0};
  o.direction_angles_deg = {std::nextafter(35.0, 36.0), std::numeric_limits<double>::quiet_NaN()};
  o.slope_fit_angles_deg = {std::nullopt, 41.2};
  o.result = R"({"angle_of_repose_deg":36.75069172130518,"seed":1})";
  ServiceDir dir("outcome-file");
  write_run_outcome(dir.path, 7, o, "0.1.0+abc");
  const auto read = read_run_outcome(dir.path, 7);
  REQUIRE(read);
  const auto& [back, version] = *read;
  CHECK(version == "0.1.0+abc");
  CHECK(back.state == RunState::Succeeded);
  CHECK(same_bits(back.wall_time, o.wall_time));
  CHECK(same_bits(*back.angle_deg, *o.angle_deg));
  CHECK(same_bits(*back.slope_fit_angle_deg, *o.slope_fit_angle_deg));
  CHECK(same_bits(back.base_radii[1], o.base_radii[1]));
  CHECK(same_bits(back.direction_angles_deg[0], o.direction_angles_deg[0]));
  CHECK(std::isnan(back.direction_angles_deg[1]));
  CHECK_FALSE(back.slope_fit_angles_deg[0]);
  CHECK(back.result == o.result);
  CHECK_FALSE(read_run_outcome(dir.path, 8));  // none yet

  std::ofstream(run_outcome_file(dir.path, 7)) << R"({"state":"succeeded","error":"","wall_time":"slow"})";
  CHECK_THROWS_WITH(read_run_outcome(dir.path, 7), Catch::Contains("outcome.json") && Catch::Contains("/wall_time"));
}

TEST_CASE("a batch's runs file gives each array task its runs, and names the line it cannot read",
          "[jobs][slurm]") {
  ServiceDir dir("runs-file");
  const auto file = dir.path / "runs.txt";
  std::ofstream(file) << "4 5 6\n7\n";
  CHECK(task_run_ids(file, 0) == std::vector<std::int64_t>{4, 5, 6});
  CHECK(task_run_ids(file, 1) == std::vector<std::int64_t>{7});
  CHECK_THROWS_WITH(task_run_ids(file, 2), Catch::Contains("no line 3"));
  std::ofstream(file) << "4 x\n";
  CHECK_THROWS_WITH(task_run_ids(file, 0), Catch::Contains("'x' is not a run id"));
}

TEST_CASE("a stage's queued runs are claimed together for one array, and a restart keeps Slurm's runs",
          "[jobs][slurm][store]") {
  ServiceDir dir("claim-stage");
  Store store(dir.db());
  const auto first = store.create_job(JobKind::Calibration, "a", 0, "{}", "design", 3,
                                      {plan("design", 1), plan("design", 2), plan("design", 3)}, "v");
  const auto second = store.create_job(JobKind::Repose, "b", 5, "{}", "single", 1, {plan("single", 9)}, "v");
  // The higher priority job's stage first, then the other's, in run order, never mixed.
  auto claimed = store.claim_stage_runs("v", 100, "batch:t1");
  REQUIRE(claimed.size() == 1);
  CHECK(claimed[0].job_id == second);
  claimed = store.claim_stage_runs("v", 2, "batch:t2");
  REQUIRE(claimed.size() == 2);
  CHECK(claimed[0].job_id == first);
  CHECK(claimed[0].index == 0);
  CHECK(claimed[1].index == 1);
  CHECK(claimed[0].executor_task == "batch:t2");
  CHECK(claimed[0].attempts == 1);
  store.set_executor_task(claimed[0].id, "42_0");
  CHECK(store.runs_in_executor().size() == 3);

  // A restart with the Slurm executor leaves them running; the local one takes them back.
  CHECK(store.requeue_interrupted_runs(true) == 0);
  store.requeue_after_task_end(claimed[0].id, true);
  const auto run = store.run(claimed[0].id);
  CHECK(run->state == RunState::Queued);
  CHECK(run->executor_task.empty());
  CHECK(run->task_failures == 1);
  CHECK(store.requeue_interrupted_runs(false) == 2);
  CHECK(store.runs_in_executor().empty());
}

TEST_CASE("a command that does not answer is killed at its deadline and says so", "[jobs][slurm]") {
  const auto start = std::chrono::steady_clock::now();
  const CommandResult slow = run_command({"sleep", "5"}, std::chrono::milliseconds(300));
  CHECK(slow.timed_out);
  CHECK(slow.status == -1);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(3));
  const CommandResult quick = run_command({"sh", "-c", "echo out; echo err >&2; exit 3"});
  CHECK_FALSE(quick.timed_out);
  CHECK(quick.status == 3);
  CHECK(quick.out == "out\n");
  CHECK(quick.message() == "err");
  CHECK(run_command({"ballast-no-such-command"}).status == 127);
}

TEST_CASE("a task whose run has no readable input fails that run alone, with the reason", "[jobs][slurm]") {
  ServiceDir dir("task-input");
  std::filesystem::create_directories(dir.path / "runs" / "5");
  std::ofstream(run_input_file(dir.path, 5)) << "{ not json";
  TaskOptions options;
  options.data_dir = dir.path;
  options.run_ids = {4, 5};
  options.engine_version = "v";
  run_task(options);
  for (std::int64_t id : {4, 5}) {
    const auto outcome = read_run_outcome(dir.path, id);
    REQUIRE(outcome);
    CHECK(outcome->first.state == RunState::Failed);
    CHECK_THAT(outcome->first.error, Catch::Contains("could not read the run's input"));
  }
}

TEST_CASE("a local service cancels the Slurm tasks an earlier run left, and waits until Slurm lets go",
          "[jobs][slurm]") {
  // scancel and squeue stand-ins on PATH: scancel logs its arguments; squeue shows task 42_0 running for its
  // first two calls (a task that takes a moment to die, writing its checkpoint), then nothing.
  ServiceDir dir("leftover-tasks");
  const std::filesystem::path bin = dir.path / "bin", log = dir.path / "calls.log", count = dir.path / "count";
  std::filesystem::create_directories(bin);
  std::ofstream(bin / "scancel") << "#!/bin/sh\necho \"scancel $*\" >> '" << log.string() << "'\n";
  std::ofstream(bin / "squeue") << "#!/bin/sh\nn=$(cat '" << count.string() << "' 2>/dev/null || echo 0)\n"
                                << "echo $((n + 1)) > '" << count.string() << "'\necho \"squeue\" >> '"
                                << log.string() << "'\n[ \"$n\" -lt 2 ] && echo '42_0|ballast-x|RUNNING|vm|None'\n"
                                << "exit 0\n";
  for (const char* name : {"scancel", "squeue"})
    std::filesystem::permissions(bin / name, std::filesystem::perms::owner_all);
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (bin.string() + ":" + old_path).c_str(), 1);

  Store store(dir.db());
  const auto job = store.create_job(JobKind::Calibration, "a", 0, "{}", "design", 2,
                                    {plan("design", 1), plan("design", 2)}, "v");
  const auto claimed = store.claim_stage_runs("v", 2, "batch:tok");
  REQUIRE(claimed.size() == 2);
  store.set_executor_task(claimed[0].id, "42_0");  // sbatch named it; the other is still the batch's marker
  const auto start = std::chrono::steady_clock::now();
  SlurmExecutor::cancel_leftover_tasks(store);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ::setenv("PATH", old_path.c_str(), 1);

  std::ifstream in(log);
  const std::string calls{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK_THAT(calls, Catch::Contains("scancel --name=ballast-tok\n") && Catch::Contains("scancel 42_0\n"));
  // Three looks at the queue: running, running, gone; half a second between them.
  std::size_t looks = 0;
  for (std::size_t at = calls.find("squeue\n"); at != std::string::npos; at = calls.find("squeue\n", at + 1)) ++looks;
  CHECK(looks == 3);
  CHECK(waited >= 1.0);
  CHECK(waited < 30.0);
  CHECK(store.job(job)->state != JobState::Failed);
}

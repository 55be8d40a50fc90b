// The service in process with real (tiny) DEM runs: a repose job end to end, and cancel.
#include "jobs/service.hpp"

#include <sched.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "jobs/data_folder.hpp"
#include "jobs/errors.hpp"
#include "jobs/pipeline.hpp"
#include "jobs_test_support.hpp"

using namespace ballast::jobs;
using ballast::test::job_data;
using ballast::test::ServiceDir;
using ballast::test::wait_for;
using nlohmann::json;

TEST_CASE("a repose job runs on a worker and stores its angle, measurements and result folder", "[jobs][service]") {
  ServiceDir dir("service-repose");
  Service service({dir.db(), dir.data(), 1});
  service.start();
  const std::int64_t id = service.submit(normalise_request(job_data("tiny_repose_job.json")));
  bool saw_progress = false;
  REQUIRE(wait_for(
      [&] {
        for (const RunningRun& r : service.running_runs(id)) saw_progress = saw_progress || r.progress.simulated_time > 0.0;
        return is_final(service.store().job(id)->state);
      },
      120));
  const JobRow job = *service.store().job(id);
  INFO(job.error);
  REQUIRE(job.state == JobState::Succeeded);
  CHECK(saw_progress);
  const auto runs = service.store().runs_of(id);
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].state == RunState::Succeeded);
  CHECK(runs[0].engine_version == job.engine_version);
  CHECK(json::parse(runs[0].input)["seed"] == 3);
  CHECK(json::parse(runs[0].input)["parameters"]["restitution"] == 0.6);
  const json result = json::parse(service.store().run_result(runs[0].id));
  CHECK(result.contains("config_sha256"));
  CHECK_FALSE(result.contains("particles"));
  // The folder is named relative to the data folder, so the database and the data folder can move together.
  CHECK(result.at("result_folder") == "runs/" + std::to_string(runs[0].id));
  CHECK(std::filesystem::exists(std::filesystem::path(dir.data()) /
                                result.at("result_folder").get<std::string>() / "result.json"));
  CHECK(run_folder(dir.data(), runs[0].id) ==
        std::filesystem::path(dir.data()) / "runs" / std::to_string(runs[0].id));
  const json summary = json::parse(job.result);
  CHECK(summary["heap"] == runs[0].heap);
  if (runs[0].heap) {
    CHECK(summary["angle_of_repose_deg"].get<double>() == *runs[0].angle_deg);
    CHECK(service.store().count_rows("measurements") == 4);
  }
}

TEST_CASE("the cores are shared out among the workers, never oversubscribed", "[jobs][service]") {
  // 2 cores: two workers of one thread each (two runs of two threads each are 4-5x slower, service.hpp).
  CHECK(engine_threads_per_run({"", "", 2, 0}, 2) == 1);
  CHECK(engine_threads_per_run({"", "", 1, 0}, 2) == 2);
  CHECK(engine_threads_per_run({"", "", 2, 0}, 8) == 4);
  CHECK(engine_threads_per_run({"", "", 3, 0}, 8) == 2);  // rounds down: 3 x 2 <= 8
  CHECK(engine_threads_per_run({"", "", 4, 0}, 2) == 1);  // more workers than cores: one each, at least
  CHECK(engine_threads_per_run({"", "", 0, 0}, 2) == 2);  // no workers (an API-only server)
  CHECK(engine_threads_per_run({"", "", 2, 0}, 0) == 1);  // the core count unknown
  CHECK(engine_threads_per_run({"", "", 2, 3}, 2) == 3);  // set by hand: as given
}

TEST_CASE("the cores counted are those the process may run on", "[jobs][service]") {
  cpu_set_t all;
  REQUIRE(sched_getaffinity(0, sizeof all, &all) == 0);
  const unsigned allowed = available_cores();
  CHECK(allowed >= 1);
  CHECK(allowed <= static_cast<unsigned>(CPU_COUNT(&all)));
  // Pinned to one core (as by taskset -c 0), the service would share out one core, not the host's.
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &all)) {
      CPU_SET(cpu, &one);
      break;
    }
  }
  REQUIRE(sched_setaffinity(0, sizeof one, &one) == 0);
  const unsigned pinned = available_cores();
  REQUIRE(sched_setaffinity(0, sizeof all, &all) == 0);
  CHECK(pinned == 1);
  CHECK(engine_threads_per_run({"", "", 1, 0}, pinned) == 1);
}

TEST_CASE("a run asking for more threads than its share runs on its share and says so", "[jobs][service]") {
  ServiceDir dir("service-threads");
  Service service({dir.db(), dir.data(), 1, 1});
  CHECK(service.threads_per_run() == 1);
  json request = job_data("tiny_repose_job.json");
  request["repose"]["threads"] = 2;
  service.start();
  const std::int64_t id = service.submit(normalise_request(request));
  REQUIRE(wait_for([&] { return is_final(service.store().job(id)->state); }, 120));
  const JobRow job = *service.store().job(id);
  INFO(job.error);
  REQUIRE(job.state == JobState::Succeeded);
  const auto runs = service.store().runs_of(id);
  REQUIRE(runs.size() == 1);
  // The run's input keeps what was asked; its result records what was used.
  CHECK(json::parse(runs[0].input)["threads"] == 2);
  CHECK(json::parse(service.store().run_result(runs[0].id))["threads"] == 1);
}

TEST_CASE("cancel stops a running job within a second and drops its queued runs", "[jobs][service]") {
  ServiceDir dir("service-cancel");
  Service service({dir.db(), dir.data(), 1});
  service.start();
  json request = job_data("tiny_repose_job.json");
  request["kind"] = "verification";
  request["repeats"] = 3;
  const std::int64_t id = service.submit(normalise_request(request));
  REQUIRE(wait_for([&] { return !service.running_runs(id).empty(); }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto start = std::chrono::steady_clock::now();
  const JobRow cancelled = service.cancel(id);
  CHECK(cancelled.state == JobState::Cancelled);
  REQUIRE(wait_for([&] { return service.running_runs(id).empty(); }, 1.0));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
  REQUIRE(wait_for([&] { return service.store().run_counts().second == 0; }, 1.0));
  for (const RunRow& r : service.store().runs_of(id)) CHECK(r.state == RunState::Cancelled);
  CHECK_THROWS_AS(service.cancel(id), Conflict);
  CHECK(service.store().job(id)->state == JobState::Cancelled);
}

TEST_CASE("a lateral job pushes a small bed's sleeper on a worker and stores the curve", "[jobs][service][lateral]") {
  ServiceDir dir("service-lateral");
  Service service({dir.db(), dir.data(), 1});
  service.start();
  json request = job_data("tiny_lateral_job.json");
  // A round to set beside the curve (made up for the test, in mm and N): compared over 0.5-2 mm, the curve's span.
  request["measured"] = {{"units", "mm"},
                         {"force_units", "N"},
                         {"tests", {{{"kind", "lateral"}, {"displacement", {0.5, 1.0, 2.0, 3.0}}, {"force", {20, 30, 40, 45}}}}}};
  const std::int64_t id = service.submit(normalise_request(request));
  std::string phases;
  REQUIRE(wait_for(
      [&] {
        for (const RunningRun& r : service.running_runs(id)) {
          if (phases.find(r.progress.phase) == std::string::npos) phases += r.progress.phase + " ";
        }
        return is_final(service.store().job(id)->state);
      },
      180));
  const JobRow job = *service.store().job(id);
  INFO(job.error);
  REQUIRE(job.state == JobState::Succeeded);
  CHECK(job.kind == JobKind::Lateral);
  const auto runs = service.store().runs_of(id);
  REQUIRE(runs.size() == 1);
  // The run's input names its test, so a Slurm task can run it without the job.
  const json input = json::parse(runs[0].input);
  REQUIRE(input.contains("lateral"));
  CHECK(input["lateral"]["seed"] == 2);
  CHECK(input["lateral"]["parameters"]["static_friction"] == 0.56);
  const json result = json::parse(service.store().run_result(runs[0].id));
  CHECK(result["test"] == "lateral");
  CHECK(result["curve"]["lateral_force"].size() >= 15);
  CHECK(std::filesystem::exists(std::filesystem::path(dir.data()) / result.at("result_folder").get<std::string>() /
                                "curve.csv"));
  const json summary = json::parse(job.result);
  CHECK(summary["run_id"] == runs[0].id);
  REQUIRE(summary["resistance"].size() == 2);
  CHECK(summary["resistance"][1]["force"].get<double>() > 0.0);
  CHECK(summary["plateau"].get<double>() > 0.0);
  CHECK(summary["bed"]["bulk_density"].contains("surface_layer"));
  CHECK_THAT(phases, Catch::Contains("push"));
  // The round beside the curve: its three readings within the 2 mm push, not the one at 3 mm.
  REQUIRE(summary.contains("measured"));
  const json& round = summary["measured"]["rounds"].at(0);
  CHECK(round["points_compared"] == 3);
  CHECK(round["rmse"].get<double>() >= 0.0);
  CHECK(round["resistance_at_2mm"]["measured"].get<double>() == Approx(40.0));
  CHECK(result["measured"] == summary["measured"]);
}

TEST_CASE("a calibration that asks for it ends with a lateral test at its verified optimum", "[jobs][service][lateral]") {
  // One factor on three levels and two centre points keep it short: 5 design runs, 2 verification runs, then
  // the lateral stage's one run at the optimum.
  json request = job_data("tiny_calibration.json");
  request["factors"] = json::array({{{"parameter", "static_friction"}, {"low", 0.5}, {"high", 0.9}}});
  request["design"] = {{"type", "factorial"}, {"levels", 3}, {"center_points", 2}, {"seed", 1}};
  request["selection"] = {{"candidates", "quadratic"}};
  request["verification"] = {{"repeats", 2}};
  request["lateral"] = job_data("tiny_lateral_job.json").at("lateral");
  ServiceDir dir("service-calibration-lateral");
  Service service({dir.db(), dir.data(), 2});
  service.start();
  const JobRequest normalised = normalise_request(request);
  CHECK(ends_with_lateral(normalised));
  CHECK(planned_run_count(normalised) == 5 + 2 + 1);
  const std::int64_t id = service.submit(normalised);
  REQUIRE(wait_for([&] { return is_final(service.store().job(id)->state); }, 400));
  const JobRow job = *service.store().job(id);
  INFO(job.error);
  REQUIRE(job.state == JobState::Succeeded);
  const auto runs = service.store().runs_of(id);
  std::vector<RunRow> lateral, verification;
  for (const RunRow& r : runs) {
    if (r.stage == "lateral") lateral.push_back(r);
    if (r.stage == "verification") verification.push_back(r);
  }
  REQUIRE(lateral.size() == 1);
  REQUIRE(verification.size() == 2);
  // The lateral test runs at the parameters the verification ran at: the optimum.
  CHECK(json::parse(lateral[0].parameters) == json::parse(verification[0].parameters));
  CHECK(json::parse(lateral[0].input).at("lateral").at("parameters") == json::parse(verification[0].parameters));
  const json result = json::parse(job.result);
  CHECK(result.contains("optimum"));
  CHECK(result.at("verification").at("n") == 2);
  CHECK(result.at("lateral").at("run_id") == lateral[0].id);
  CHECK(result.at("lateral").at("plateau").get<double>() > 0.0);
}

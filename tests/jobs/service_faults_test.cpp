// What the service does when things go wrong that a request cannot cause: a run whose input the engine
// cannot take, a job a hand-edited or damaged file left without runs. Each becomes a failed run or job with
// the reason; the workers and the server go on.
#include <catch2/catch.hpp>
#include <fstream>

#include "jobs/data_folder.hpp"
#include "jobs/service.hpp"
#include "jobs_test_support.hpp"

using namespace ballast::jobs;
using ballast::test::job_data;
using ballast::test::ServiceDir;
using ballast::test::wait_for;
using nlohmann::json;

namespace {

/// A stored repose job whose one run has `input` as its repose config (the request itself is sound).
std::int64_t job_with_input(Store& store, const std::string& input) {
  const JobRequest request = normalise_request(job_data("tiny_repose_job.json"));
  return store.create_job(JobKind::Repose, "damaged", 0, request.full.dump(), "single", 1,
                          {{"single", request.parameters.dump(), 1, input, "{}"}}, "test");
}

}  // namespace

TEST_CASE("a run the engine cannot take fails with the reason, and its worker goes on to the next",
          "[jobs][service][faults]") {
  ServiceDir dir("faults-run");
  Service service({dir.db(), dir.data(), 1});
  // Neither is a config a request could submit: one is not JSON, one is refused by the repose schema.
  const std::int64_t broken = job_with_input(service.store(), "{not json");
  const std::int64_t refused = job_with_input(service.store(), R"({"cylinder": {"diameter": -1}})");
  service.start();
  REQUIRE(wait_for([&] { return is_final(service.store().job(refused)->state); }, 30));
  REQUIRE(is_final(service.store().job(broken)->state));

  const RunRow first = service.store().runs_of(broken).at(0);
  CHECK(first.state == RunState::Failed);
  CHECK_THAT(first.error, Catch::Contains("unexpected error") && Catch::Contains("parse error"));
  const JobRow a = *service.store().job(broken);
  CHECK(a.state == JobState::Failed);
  CHECK_THAT(a.error, Catch::Contains("run " + std::to_string(first.id) + " failed"));

  const RunRow second = service.store().runs_of(refused).at(0);
  CHECK(second.state == RunState::Failed);
  CHECK_THAT(second.error, Catch::Contains("/cylinder/diameter"));
  CHECK(service.store().job(refused)->state == JobState::Failed);
  CHECK(service.store().run_counts() == std::pair<std::int64_t, std::int64_t>{0, 0});

  // The same worker still takes work (it looks for runs at least every 250 ms).
  const std::int64_t later = job_with_input(service.store(), "[]");
  REQUIRE(wait_for([&] { return is_final(service.store().job(later)->state); }, 30));
  CHECK_THAT(service.store().runs_of(later).at(0).error, Catch::Contains("repose config"));
  service.stop();
}

TEST_CASE("a job left without runs fails at start with the reason instead of stopping the server",
          "[jobs][service][faults]") {
  ServiceDir dir("faults-empty");
  std::int64_t id = 0;
  {
    Store store(dir.db());
    const JobRequest request = normalise_request(job_data("tiny_repose_job.json"));
    id = store.create_job(JobKind::Repose, "no runs", 0, request.full.dump(), "single", 1, {}, "test");
  }
  Service service({dir.db(), dir.data(), 0});
  REQUIRE_NOTHROW(service.start());
  const JobRow job = *service.store().job(id);
  CHECK(job.state == JobState::Failed);
  CHECK_THAT(job.error, Catch::Contains("single stage"));
}

TEST_CASE("a run whose result folder cannot be made fails at once with the folder and the reason",
          "[jobs][service][faults]") {
  ServiceDir dir("faults-folder");
  Service service({dir.db(), dir.data(), 1});
  const JobRequest request = normalise_request(job_data("tiny_repose_job.json"));
  const std::int64_t id = service.submit(request);
  const RunRow run = service.store().runs_of(id).at(0);
  // A file where the run's folder must go, as a full or read-only disk would refuse it: the run cannot keep
  // a checkpoint or its result, so it fails before an hour of DEM rather than after.
  std::filesystem::create_directories(std::filesystem::path(dir.data()) / "runs");
  std::ofstream(run_folder(dir.data(), run.id)) << "in the way";
  service.start();
  REQUIRE(wait_for([&] { return is_final(service.store().job(id)->state); }, 30));
  const RunRow failed = service.store().runs_of(id).at(0);
  CHECK(failed.state == RunState::Failed);
  CHECK_THAT(failed.error, Catch::Contains("result folder DATA/runs/" + std::to_string(run.id)) &&
                               Catch::Contains("cannot be made"));
  CHECK(failed.wall_time.value_or(0.0) < 1.0);
  CHECK(service.store().job(id)->state == JobState::Failed);
  service.stop();
}

// ballast restore's reading of an export folder (tests/data/jobs/export: three runs of a tiny calibration as
// scripts/export-job wrote them, one succeeded, one running, one queued) and its refusals.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "jobs/errors.hpp"
#include "jobs/job_restore.hpp"
#include "jobs_test_support.hpp"

using namespace ballast::jobs;
using ballast::test::ServiceDir;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kExport = fs::path(BALLAST_TEST_DATA) / "jobs" / "export";

json read(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

void write(const fs::path& path, const json& value) { std::ofstream(path) << value.dump(); }

// A copy of the example export, edited by `edit(job, runs)`.
fs::path edited_export(const ServiceDir& dir, const std::function<void(json&, json&)>& edit) {
  const fs::path out = dir.path / "export";
  fs::create_directories(out);
  json job = read(kExport / "job.json"), runs = read(kExport / "runs.json");
  edit(job, runs);
  write(out / "job.json", job);
  write(out / "runs.json", runs);
  return out;
}

std::string restore_error(const fs::path& from, const ServiceDir& dir) {
  Store store(dir.db());
  try {
    restore_job(store, from, dir.data());
  } catch (const RestoreError& error) {
    CHECK(store.count_rows("jobs") == 0);
    return error.what();
  }
  return "";
}

}  // namespace

TEST_CASE("an exported job is restored with its ids, its finished runs as they were, the rest queued",
          "[jobs][restore]") {
  ServiceDir dir("restore-example");
  Store store(dir.db());
  const json exported_runs = read(kExport / "runs.json");
  const RestoreSummary s = restore_job(store, kExport, dir.data());
  CHECK(s.job_id == 1);
  CHECK(s.runs_finished == 1);
  CHECK(s.runs_queued == 2);
  CHECK(s.checkpoints == 0);
  const auto job = store.job(1);
  REQUIRE(job);
  CHECK(job->state == JobState::Running);
  CHECK(job->engine_version == read(kExport / "job.json").at("engine_version"));
  CHECK(job->planned_runs == 11);  // 9 design runs of the face-centred composite and 2 verification runs
  const std::vector<RunRow> runs = store.runs_of(1);
  REQUIRE(runs.size() == 3);
  const json& done = exported_runs.at(0);
  CHECK(runs[0].id == 1);
  CHECK(runs[0].state == RunState::Succeeded);
  CHECK(runs[0].angle_deg == done.at("angle_of_repose_deg").get<double>());
  CHECK(runs[0].finished_at == done.at("finished_at").get<std::string>());
  CHECK(json::parse(store.run_result(1)) == done.at("result"));
  CHECK(store.count_rows("measurements") == 4);
  CHECK(runs[1].id == 7);
  CHECK(runs[1].state == RunState::Queued);  // it was running on the other machine
  CHECK(runs[1].attempts == 1);
  CHECK(runs[1].started_at.empty());
  CHECK(json::parse(runs[1].input) == exported_runs.at(1).at("input"));
  CHECK(store.lab_set(1).has_value() == read(kExport / "job.json").at("request").contains("lab"));
  CHECK_THROWS_AS(restore_job(store, kExport, dir.data()), Conflict);
  CHECK(store.count_rows("runs") == 3);
}

TEST_CASE("an export that cannot be restored is refused, naming the file and the field, and nothing is stored",
          "[jobs][restore]") {
  SECTION("a run of another job") {
    ServiceDir dir("restore-other-job");
    const fs::path from = edited_export(dir, [](json&, json& runs) { runs[0]["job_id"] = 2; });
    CHECK_THAT(restore_error(from, dir), Catch::Contains("runs.json: /0/job_id: the run belongs to job 2"));
  }
  SECTION("a succeeded run without its result") {
    ServiceDir dir("restore-no-result");
    const fs::path from = edited_export(dir, [](json&, json& runs) { runs[0]["result"] = nullptr; });
    CHECK_THAT(restore_error(from, dir), Catch::Contains("/0/result: a succeeded run needs its result"));
  }
  SECTION("a job without its engine version") {
    ServiceDir dir("restore-no-engine");
    const fs::path from = edited_export(dir, [](json& job, json&) { job.erase("engine_version"); });
    CHECK_THAT(restore_error(from, dir), Catch::Contains("job.json: /engine_version: missing"));
  }
  SECTION("two runs at one place of a stage") {
    ServiceDir dir("restore-twice");
    const fs::path from = edited_export(dir, [](json&, json& runs) { runs[2]["index"] = runs[1]["index"]; });
    CHECK_THAT(restore_error(from, dir), Catch::Contains("/2/index: a second run at index"));
  }
  SECTION("a checkpoint cut short") {
    ServiceDir dir("restore-checkpoint");
    const fs::path from = edited_export(dir, [](json&, json&) {});
    fs::create_directories(from / "checkpoints");
    std::ofstream(from / "checkpoints" / "run-7.bin.gz", std::ios::binary) << "\x1f\x8b\x08\x00 cut";
    CHECK_THAT(restore_error(from, dir), Catch::Contains("run-7.bin.gz: not a complete gzip file"));
    CHECK_FALSE(fs::exists(fs::path(dir.data()) / "runs" / "7" / "checkpoint.bin"));
  }
  SECTION("no export at all") {
    ServiceDir dir("restore-missing");
    CHECK_THAT(restore_error(dir.path / "nothing", dir), Catch::Contains("job.json: cannot be read"));
  }
}

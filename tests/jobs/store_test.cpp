#include <sqlite3.h>

#include <catch2/catch.hpp>

#include "jobs/errors.hpp"
#include "jobs/store.hpp"
#include "jobs_test_support.hpp"

using namespace ballast::jobs;
using ballast::test::ServiceDir;

namespace {

void raw_sql(const std::string& file, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(file.c_str(), &db) == SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  const std::string text = message ? message : "";
  sqlite3_free(message);
  sqlite3_close(db);
  REQUIRE(rc == SQLITE_OK);
  REQUIRE(text.empty());
}

RunPlan plan(const std::string& stage, std::int64_t seed) { return {stage, R"({"restitution":0.7})", seed, R"({"seed":1})", "{}"}; }

}  // namespace

TEST_CASE("a new database gets the current schema version and every table", "[jobs][store]") {
  ServiceDir dir("store-new");
  Store store(dir.db());
  CHECK(store.schema_version() == current_schema_version());
  for (const char* table : {"jobs", "runs", "measurements", "surfaces", "lab_sets"}) CHECK(store.count_rows(table) == 0);
  CHECK_THROWS_AS(store.count_rows("sqlite_master; DROP TABLE jobs"), StoreError);
}

TEST_CASE("an older database is migrated forward, a newer one refused", "[jobs][store]") {
  ServiceDir dir("store-migrate");
  { Store store(dir.db()); }
  // A version-1 file: the tables without the queue's indexes and the Slurm executor's columns.
  raw_sql(dir.db(), "DROP INDEX runs_by_state; DROP INDEX jobs_by_state; ALTER TABLE runs DROP COLUMN executor_task; "
                    "ALTER TABLE runs DROP COLUMN task_failures; UPDATE schema_version SET version = 1;");
  {
    Store store(dir.db());
    CHECK(store.schema_version() == current_schema_version());
  }
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(dir.db().c_str(), &db) == SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*) FROM sqlite_master WHERE type = 'index' AND name = 'runs_by_state'", -1, &stmt, nullptr);
  REQUIRE(sqlite3_step(stmt) == SQLITE_ROW);
  CHECK(sqlite3_column_int(stmt, 0) == 1);
  sqlite3_finalize(stmt);
  sqlite3_close(db);

  raw_sql(dir.db(), "UPDATE schema_version SET version = 99;");
  CHECK_THROWS_WITH(Store(dir.db()), Catch::Contains("schema version 99") && Catch::Contains("newer"));
}

TEST_CASE("a store opened read-only reads what the file holds and refuses every write with the reason",
          "[jobs][store][read-only]") {
  ServiceDir dir("store-read-only");
  std::int64_t id = 0;
  {
    Store store(dir.db());
    id = store.create_job(JobKind::Calibration, "kept", 0, "{}", "design", 2, {plan("design", 1), plan("design", 2)},
                          "test");
    CHECK_FALSE(store.read_only());
  }
  Store store(dir.db(), OpenMode::ReadOnly);
  CHECK(store.read_only());
  CHECK(store.read_only_reason() == "opened read-only on request");
  CHECK(store.schema_version() == current_schema_version());
  CHECK(store.job(id)->name == "kept");
  CHECK(store.runs_of(id).size() == 2);
  // SQLite itself refuses the write, so no path of the service can change the file by mistake.
  CHECK_THROWS_WITH(store.claim_next_run("test"), Catch::Contains("readonly"));
  CHECK_THROWS_AS(store.cancel_job(id), StoreError);
  CHECK(store.job(id)->state == JobState::Queued);

  // A read-only file cannot be migrated: it is refused with both versions rather than misread.
  raw_sql(dir.db(), "UPDATE schema_version SET version = 1;");
  CHECK_THROWS_WITH(Store(dir.db(), OpenMode::ReadOnly),
                    Catch::Contains("schema version 1") && Catch::Contains("cannot be migrated"));
  // Nor can a file that is not there be made.
  CHECK_THROWS_WITH(Store((dir.path / "none.db").string(), OpenMode::ReadOnly),
                    Catch::Contains("cannot open database"));
}

TEST_CASE("runs are claimed by job priority, then submission, then run order", "[jobs][store]") {
  ServiceDir dir("store-claim");
  Store store(dir.db());
  const auto low = store.create_job(JobKind::Verification, "low", 0, "{}", "verification", 2,
                                    {plan("verification", 1), plan("verification", 2)}, "test");
  const auto high = store.create_job(JobKind::Repose, "high", 5, "{}", "single", 1, {plan("single", 3)}, "test");
  const auto first = store.claim_next_run("v1");
  REQUIRE(first);
  CHECK(first->job_id == high);
  CHECK(first->state == RunState::Running);
  CHECK(first->attempts == 1);
  CHECK(store.job(high)->state == JobState::Running);
  const auto second = store.claim_next_run("v1");
  const auto third = store.claim_next_run("v1");
  REQUIRE(second);
  REQUIRE(third);
  CHECK(second->job_id == low);
  CHECK(second->index == 0);
  CHECK(third->index == 1);
  CHECK_FALSE(store.claim_next_run("v1"));
  CHECK(store.run_counts() == std::pair<std::int64_t, std::int64_t>{0, 3});
}

TEST_CASE("runs left running by a dead process are queued again, finished ones kept", "[jobs][store]") {
  ServiceDir dir("store-requeue");
  std::int64_t job = 0;
  {
    Store store(dir.db());
    job = store.create_job(JobKind::Verification, "v", 0, "{}", "verification", 2,
                           {plan("verification", 1), plan("verification", 2)}, "test");
    const auto a = store.claim_next_run("v1");
    store.claim_next_run("v1");
    RunOutcome done;
    done.heap = true;
    done.angle_deg = 31.5;
    done.base_radii = {0.1, 0.11};
    done.direction_angles_deg = {30.0, 33.0};
    done.slope_fit_angles_deg = {29.0, std::nullopt};
    done.result = R"({"angle_of_repose_deg":31.5})";
    store.record_run(a->id, done);
  }
  Store store(dir.db());
  CHECK(store.requeue_interrupted_runs() == 1);
  const auto runs = store.runs_of(job);
  REQUIRE(runs.size() == 2);
  CHECK(runs[0].state == RunState::Succeeded);
  CHECK(runs[0].angle_deg == 31.5);
  CHECK(store.run_result(runs[0].id) == R"({"angle_of_repose_deg":31.5})");
  CHECK(store.count_rows("measurements") == 2);
  CHECK(runs[0].heap_reason.empty());
  CHECK(runs[1].state == RunState::Queued);
  const auto again = store.claim_next_run("v1");
  REQUIRE(again);
  CHECK(again->id == runs[1].id);
  CHECK(again->attempts == 2);
}

TEST_CASE("a run without a heap keeps the reason its result gives", "[jobs][store]") {
  ServiceDir dir("store-heap-reason");
  Store store(dir.db());
  const std::int64_t job = store.create_job(JobKind::Verification, "v", 0, "{}", "verification", 2,
                                            {plan("verification", 1), plan("verification", 2)}, "test");
  RunOutcome flat;
  flat.heap = false;
  flat.result = R"({"heap":false,"heap_reason":"apex height 0.01 m is under 2 mean diameters"})";
  store.record_run(store.claim_next_run("v1")->id, flat);
  RunOutcome damaged;  // a result that is not JSON must not break the listing
  damaged.heap = false;
  damaged.result = "{not json";
  store.record_run(store.claim_next_run("v1")->id, damaged);
  const auto runs = store.runs_of(job);
  REQUIRE(runs.size() == 2);
  CHECK(runs[0].heap_reason == "apex height 0.01 m is under 2 mean diameters");
  CHECK(runs[1].heap_reason.empty());
  CHECK(store.run(runs[0].id)->heap_reason == runs[0].heap_reason);
}

TEST_CASE("cancelling drops queued runs, names running ones, and refuses a final job", "[jobs][store]") {
  ServiceDir dir("store-cancel");
  Store store(dir.db());
  const auto job = store.create_job(JobKind::Verification, "v", 0, "{}", "verification", 3,
                                    {plan("verification", 1), plan("verification", 2), plan("verification", 3)}, "t");
  const auto running = store.claim_next_run("v1");
  const auto ids = store.cancel_job(job);
  REQUIRE(ids.size() == 1);
  CHECK(ids[0] == running->id);
  CHECK(store.job(job)->state == JobState::Cancelled);
  CHECK_FALSE(store.claim_next_run("v1"));
  CHECK_THROWS_AS(store.cancel_job(job), Conflict);
  CHECK_THROWS_AS(store.cancel_job(job + 100), NotFound);
}

TEST_CASE("a failing transaction leaves nothing behind", "[jobs][store]") {
  ServiceDir dir("store-rollback");
  Store store(dir.db());
  CHECK_THROWS_WITH(store.transaction([&] {
    store.create_job(JobKind::Repose, "r", 0, "{}", "single", 1, {plan("single", 1)}, "t");
    throw std::runtime_error("boom");
  }),
                    "boom");
  CHECK(store.count_rows("jobs") == 0);
  CHECK(store.count_rows("runs") == 0);
}

TEST_CASE("a run still running when its job was cancelled is cancelled on requeue, not queued for ever",
          "[jobs][store]") {
  ServiceDir dir("store-requeue-cancelled");
  std::int64_t cancelled = 0, live = 0;
  {
    Store store(dir.db());
    cancelled = store.create_job(JobKind::Verification, "c", 0, "{}", "verification", 2,
                                 {plan("verification", 1), plan("verification", 2)}, "t");
    live = store.create_job(JobKind::Repose, "l", 0, "{}", "single", 1, {plan("single", 3)}, "t");
    const auto a = store.claim_next_run("v1");
    const auto b = store.claim_next_run("v1");
    const auto c = store.claim_next_run("v1");
    REQUIRE(c);
    CHECK(store.cancel_job(cancelled).size() == 2);
    // A shutdown stops one of the cancelled job's runs before the worker records it: it is not queued again.
    store.requeue_run(a->id);
    CHECK(store.run(a->id)->state == RunState::Cancelled);
    (void)b;
  }
  // The process dies with the other two running; the next start queues only the live job's run.
  Store store(dir.db());
  CHECK(store.requeue_interrupted_runs() == 1);
  for (const RunRow& r : store.runs_of(cancelled)) CHECK(r.state == RunState::Cancelled);
  CHECK(store.runs_of(live).at(0).state == RunState::Queued);
  CHECK(store.run_counts() == std::pair<std::int64_t, std::int64_t>{1, 0});
}

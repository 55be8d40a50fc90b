// End to end: the real `ballast serve` on a free loopback port with a fresh SQLite file, spoken to over
// HTTP as curl would. The tiny repose config makes a calibration's angles mostly seed noise, so these tests
// check structure and bookkeeping, not the optimum's value.
#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "server_process.hpp"
#include "server_test_support.hpp"
#include "stats/csv_table.hpp"

using namespace ballast;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json get(httplib::Client& c, const std::string& path, int expected = 200) {
  const auto r = c.Get(path.c_str());
  REQUIRE(r);
  INFO("GET " << path << " -> " << r->body);
  REQUIRE(r->status == expected);
  return json::parse(r->body);
}

/// Polls a job until it is final (or the time is up); returns it.
json wait_final(httplib::Client& c, const std::string& url, double seconds) {
  json job;
  test::wait_for([&] {
    job = get(c, url);
    const std::string s = job.at("state");
    return s == "succeeded" || s == "failed" || s == "cancelled";
  }, seconds);
  return job;
}

std::int64_t sql_count(const std::string& db_file, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open_v2(db_file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  REQUIRE(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(stmt) == SQLITE_ROW);
  const std::int64_t n = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return n;
}

/// Checks a problem response: its status, media type, and that its detail names `needle`.
void check_problem(const httplib::Result& r, int status, const std::string& needle) {
  REQUIRE(r);
  INFO(r->body);
  CHECK(r->status == status);
  CHECK(r->get_header_value("Content-Type") == "application/problem+json");
  const json p = json::parse(r->body);
  CHECK(p.at("status") == status);
  CHECK_THAT(p.at("detail").get<std::string>(), Catch::Contains(needle));
}

}  // namespace

// [fixture]: CTest runs this case on its own as the setup of the "tiny_calibration" fixture (tests/CMakeLists.txt),
// once per ctest run, before the web-page tests that read what it leaves behind.
TEST_CASE("a tiny calibration end to end: 15 runs, a surface with its ANOVA, an optimum, a verification",
          "[e2e][calibration][fixture]") {
  // A failed run leaves no fixture behind, rather than last time's.
  const fs::path fixtures(BALLAST_FIXTURE_DIR);
  fs::remove(fixtures / "tiny_calibration.db");
  fs::remove_all(fixtures / "tiny_calibration_data");
  test::ServiceDir dir("e2e-calibration");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string());
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(30, 0);
  const auto start = std::chrono::steady_clock::now();
  const auto posted = c.Post("/api/v1/jobs", test::job_data("tiny_calibration.json").dump(), "application/json");
  REQUIRE(posted);
  REQUIRE(posted->status == 201);
  const json created = json::parse(posted->body);
  const std::string url = created.at("url");
  CHECK(posted->get_header_value("Location") == url);

  // Bad requests while the workers are busy: each its 4xx naming the problem, and the server stays up.
  check_problem(c.Post("/api/v1/jobs", "{\"kind\": \"calibration\",", "application/json"), 400, "not valid JSON");
  check_problem(c.Post("/api/v1/jobs", R"({"kind": "sculpture"})", "application/json"), 400, "/kind");
  check_problem(c.Post("/api/v1/jobs", R"({"kind": "repose", "parameters": {"restitution": 2}})", "application/json"), 400,
                "/parameters/restitution");
  check_problem(c.Post("/api/v1/jobs", R"({"kind": "calibration", "factors": [{"parameter": "restitution", "low": 0.5}]})",
                       "application/json"),
                400, "high");
  check_problem(c.Post("/api/v1/jobs", R"({"name": "no kind"})", "application/json"), 400, "kind");
  check_problem(c.Post("/api/v1/jobs", std::string(50u << 20, ' '), "application/json"), 413, "too large");
  check_problem(c.Get("/api/v1/jobs/424242"), 404, "job 424242");
  check_problem(c.Get("/api/v1/runs/424242"), 404, "run 424242");
  CHECK(get(c, "/api/v1/health").at("status") == "ok");

  const json job = wait_final(c, url, 900);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "tiny calibration end to end: " << wall << " s wall on this machine\n";
  INFO(job.dump(2) << server.log_text());
  REQUIRE(job.at("state") == "succeeded");
  CHECK(job.at("progress").at("runs_done") == 18);
  CHECK(job.at("progress").at("runs_total") == 18);

  const json runs = get(c, url + "/runs").at("runs");
  REQUIRE(runs.size() == 18);
  int design = 0, verification = 0;
  for (const json& r : runs) {
    design += r.at("stage") == "design";
    verification += r.at("stage") == "verification";
    CHECK(r.at("state") == "succeeded");
  }
  CHECK(design == 15);
  CHECK(verification == 3);
  const json run = get(c, runs.at(0).at("url"));
  CHECK(run.at("input").at("parameters") == run.at("parameters"));
  CHECK(run.at("engine_version") == job.at("engine_version"));
  CHECK(run.at("result").contains("config_sha256"));

  const auto surface_response = c.Get((url + "/surface").c_str());
  REQUIRE(surface_response);
  REQUIRE(surface_response->status == 200);
  const json surface = json::parse(surface_response->body);
  CHECK_NOTHROW(test::response_validator("/api/v1/jobs/{id}/surface", "get", 200, "application/json").validate(surface));
  CHECK(surface.at("terms").at(0) == "1");
  CHECK(surface.at("anova").at("total").at("df") == surface.at("statistics").at("runs").get<int>() - 1);
  CHECK(surface.at("anova").at("pure_error").at("df") == 2);  // the three centre points
  CHECK(surface.at("grids").size() == 3);
  const json optimum = surface.at("optimum");
  const json limits = test::job_data("tiny_calibration.json").at("factors");
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const double v = optimum.at("best").at("parameters").at(limits[i].at("parameter").get<std::string>());
    CHECK(v >= limits[i].at("low").get<double>() - 1e-9);
    CHECK(v <= limits[i].at("high").get<double>() + 1e-9);
  }
  if (!optimum.at("target_reached").get<bool>()) CHECK_THAT(optimum.at("status").get<std::string>(), Catch::Contains("closest") || Catch::Contains("band"));

  const json v = job.at("result").at("verification");
  CHECK(v.at("runs").size() == 3);
  CHECK(v.at("t_test").at("test") == "one-sample t test against the target mean");
  for (const auto& [name, value] : optimum.at("best").at("parameters").items()) CHECK(v.at("parameters").at(name) == value);
  CHECK(v.at("equivalence").contains("equivalent"));
  for (const json& r : runs) {
    if (r.at("stage") == "verification") {
      for (const auto& [name, value] : optimum.at("best").at("parameters").items()) CHECK(r.at("parameters").at(name) == value);
    }
  }
  // The runs as CSV, as R and Design-Expert read them: one row per design run, the factors by letter in
  // actual units with the same values as the JSON, and the angles.
  const auto table_response = c.Get((url + "/runs.csv?stage=design").c_str());
  REQUIRE(table_response);
  REQUIRE(table_response->status == 200);
  CHECK_THAT(table_response->get_header_value("Content-Type"), Catch::StartsWith("text/csv"));
  std::istringstream table_text(table_response->body);
  const stats::CsvTable table = stats::CsvTable::read(table_text, "runs.csv");
  REQUIRE(table.rows() == 15);
  const std::vector<double> restitution = table.numbers("A"), run_ids = table.numbers("run_id");
  // A run without a heap has an empty angle cell, so the angles are read as text.
  std::vector<std::string> lines;
  std::istringstream line_text(table_response->body);
  for (std::string line; std::getline(line_text, line);) lines.push_back(line);
  const auto cells = [](const std::string& line) {
    std::vector<std::string> out(1);
    for (char ch : line) {
      if (ch == ',') {
        out.emplace_back();
      } else {
        out.back().push_back(ch);
      }
    }
    return out;
  };
  const std::vector<std::string> header = cells(lines.at(0));
  const auto angle_column = std::find(header.begin(), header.end(), "angle_of_repose_deg") - header.begin();
  for (std::size_t k = 0; k < table.rows(); ++k) {
    const json row_run = get(c, "/api/v1/runs/" + std::to_string(static_cast<std::int64_t>(run_ids[k])));
    CHECK(restitution[k] == row_run.at("parameters").at("restitution").get<double>());
    const std::string angle = cells(lines.at(k + 1)).at(static_cast<std::size_t>(angle_column));
    if (row_run.at("angle_of_repose_deg").is_number()) {
      CHECK(std::stod(angle) == row_run.at("angle_of_repose_deg").get<double>());
    } else {
      CHECK(angle.empty());
    }
  }
  check_problem(c.Get((url + "/runs.csv?stage=final").c_str()), 400, "stage");
  CHECK(get(c, "/api/v1/health").at("status") == "ok");

  // Stopped cleanly (SIGTERM), the database holds everything the API showed.
  REQUIRE(server.stop(SIGTERM) == 0);
  CHECK(sql_count(dir.db(), "SELECT count(*) FROM jobs") == 1);
  CHECK(sql_count(dir.db(), "SELECT count(*) FROM runs WHERE state = 'succeeded' AND engine_version IS NOT NULL") == 18);
  CHECK(sql_count(dir.db(), "SELECT count(*) FROM surfaces") == 1);
  CHECK(sql_count(dir.db(), "SELECT count(*) FROM measurements") >= 4);
  CHECK(sql_count(dir.db(), "SELECT count(*) FROM jobs WHERE state = 'succeeded' AND result LIKE '%t_test%'") == 1);
  // Kept for the web-page tests, so that they need not run a calibration of their own: the database and the
  // data folder, whose runs/ID/ result folders (result.json, snapshots/) the heap pictures are drawn from (a
  // server started on the copies finds them as DATA/runs/ID).
  fs::create_directories(fixtures);
  fs::copy_file(dir.db(), fixtures / "tiny_calibration.db", fs::copy_options::overwrite_existing);
  fs::copy(dir.data(), fixtures / "tiny_calibration_data", fs::copy_options::recursive);
  for (const json& r : runs) {
    const fs::path folder = fixtures / "tiny_calibration_data" / "runs" / std::to_string(r.at("id").get<std::int64_t>());
    INFO(folder);
    CHECK(fs::is_regular_file(folder / "result.json"));
    CHECK(fs::is_regular_file(folder / "snapshots" / "final.json"));
  }
}

TEST_CASE("a lateral job over HTTP: submitted as curl would, its curve at GET /runs/{id}", "[e2e][lateral]") {
  test::ServiceDir dir("e2e-lateral");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string());
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(30, 0);
  // A bed whose sleepers leave no crib is refused at once, naming the field.
  check_problem(c.Post("/api/v1/jobs", R"({"kind": "lateral", "lateral": {"bed": {"sleeper_spacing": 0.3}}})",
                       "application/json"),
                400, "/lateral/bed/sleeper_spacing");
  check_problem(c.Post("/api/v1/jobs", R"({"kind": "lateral", "lateral": {"push": {"speed": -1}}})", "application/json"),
                400, "/lateral/push/speed");
  const auto posted = c.Post("/api/v1/jobs", test::job_data("tiny_lateral_job.json").dump(), "application/json");
  REQUIRE(posted);
  REQUIRE(posted->status == 201);
  const std::string url = json::parse(posted->body).at("url");
  const json job = wait_final(c, url, 240);
  INFO(job.dump());
  REQUIRE(job.at("state") == "succeeded");
  CHECK(job.at("kind") == "lateral");
  const json& result = job.at("result");
  CHECK(result.at("plateau").get<double>() > 0.0);
  const std::int64_t run_id = result.at("run_id");
  const json run = get(c, "/api/v1/runs/" + std::to_string(run_id));
  const json& curve = run.at("result").at("curve");
  CHECK(curve.at("displacement").size() == curve.at("lateral_force").size());
  CHECK(curve.at("displacement").size() >= 15);
  CHECK(run.at("result").at("share").contains("shoulder"));
}

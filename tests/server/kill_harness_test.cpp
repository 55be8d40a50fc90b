// Random kills with nothing lost: a tiny calibration is run while the server is killed again and again
// (SIGKILL at random moments, and at each named fault point: before, inside and after a run's commit,
// inside the surface fit, inside the verification report), restarted each time on the same database and
// data folder. Afterwards the job has finished, no finished run was lost or run again, the database is
// intact, and the surface, the optimum and the verification are the very ones of an uninterrupted run.
// The short form runs in CTest; BALLAST_KILLS=20 build/tests/ballast_server_tests "[kill]" is the long one.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <random>
#include <thread>

#include "calibration_helpers.hpp"
#include "jobs/sqlite.hpp"
#include "jobs/store.hpp"
#include "server_process.hpp"

using namespace ballast;
using namespace ballast::test;
using nlohmann::json;

TEST_CASE("a calibration killed at random moments and at every fault point finishes as if never killed",
          "[e2e][kill]") {
  const json reference = uninterrupted_calibration("kill-reference");

  test::ServiceDir dir("kill-harness");
  const int random_kills = std::getenv("BALLAST_KILLS") ? std::atoi(std::getenv("BALLAST_KILLS")) : 3;
  const std::vector<std::string> faults = {"run-commit-before", "run-commit-inside", "run-commit-after",
                                           "surface-fit", "verification-report"};
  std::mt19937 random(20261218);
  std::map<std::int64_t, std::string> seen;  // every run seen finished, and when it finished
  int restarts = 0, kills = 0, fault_deaths = 0;
  bool submitted = false, done = false;
  const auto start = std::chrono::steady_clock::now();
  // Each fault point arms one life of the server; then random kills; then a server that is let finish.
  std::vector<std::string> lives = faults;
  for (int k = 0; k < random_kills; ++k) lives.insert(lives.begin() + (k * 2) % (lives.size() + 1), "random");
  lives.push_back("finish");
  for (const std::string& life : lives) {
    if (done) break;
    if (life != "random" && life != "finish") ::setenv("BALLAST_FAULT", life.c_str(), 1);
    test::ServerProcess server(dir.db(), dir.data(),
                               (dir.path / ("life-" + std::to_string(restarts) + ".log")).string());
    ::unsetenv("BALLAST_FAULT");
    ++restarts;
    httplib::Client c("127.0.0.1", server.port());
    if (!submitted) {
      REQUIRE(c.Post("/api/v1/jobs", small_calibration().dump(), "application/json")->status == 201);
      submitted = true;
    }
    if (life == "random") {
      std::this_thread::sleep_for(
          std::chrono::milliseconds(std::uniform_int_distribution<int>(300, 4000)(random)));
      if (server.alive()) {
        server.stop(SIGKILL);
        ++kills;
      }
    } else {
      // Until the armed point kills it, or the job ends.
      test::wait_for(
          [&] {
            if (!server.alive()) return true;
            const auto r = c.Get("/api/v1/jobs/1");
            return r && r->status == 200 && final_state(json::parse(r->body).at("state"));
          },
          600);
      if (server.alive()) {
        done = final_state(get(c, "/api/v1/jobs/1").at("state"));
        if (life != "finish")
          UNSCOPED_INFO("fault point " << life << " was not reached before the job ended");
      } else {
        ++fault_deaths;
      }
    }
    server.stop(SIGKILL);
    // No run seen finished may have been lost or run again.
    for (const auto& [id, at] : finished_runs(dir.db())) {
      const auto it = seen.find(id);
      if (it != seen.end()) CHECK(it->second == at);
      seen[id] = at;
    }
  }
  REQUIRE(done);
  for (const auto& [id, at] : seen) CHECK(finished_runs(dir.db()).at(id) == at);

  test::ServerProcess reader(dir.db(), dir.data(), (dir.path / "reader.log").string(), 0);
  httplib::Client c("127.0.0.1", reader.port());
  const json killed = comparable(c);
  CHECK(killed.at("state") == "succeeded");
  CHECK(killed.at("result") == reference.at("result"));
  CHECK(killed.at("surface") == reference.at("surface"));
  {
    jobs::Database db(dir.db());
    jobs::Statement check(db, "PRAGMA integrity_check");
    REQUIRE(check.step());
    CHECK(check.text(0) == "ok");
  }
  int redone = 0, takes = 0;
  const json runs = get(c, "/api/v1/jobs/1/runs");
  for (const json& r : runs.at("runs")) {
    redone += r.at("attempts").get<int>() > 1;
    takes += r.at("attempts").get<int>();
  }
  std::cout << "kill harness: " << kills << " random kills, " << fault_deaths << " deaths at fault points, "
            << restarts << " server lives, " << runs.at("runs").size() << " runs in " << takes << " takes ("
            << redone << " redone because they were running), "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
  CHECK(fault_deaths >= 4);  // every point but possibly one that the job ended before reaching
  CHECK(redone >= 1);        // at least the run whose commit the first fault point cut off
}

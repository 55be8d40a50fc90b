#pragma once
// A small calibration for end-to-end tests that interrupt one (kills, a move to another machine), and what
// such a test compares with the uninterrupted run.
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>

#include "jobs/store.hpp"
#include "server_process.hpp"
#include "server_test_support.hpp"  // last of the project headers: it brings httplib.h

namespace ballast::test {

// Two factors on a face-centred composite with one centre point (9 runs), then 2 verification runs.
inline nlohmann::json small_calibration() {
  nlohmann::json request = job_data("tiny_calibration.json");
  request["factors"] =
      nlohmann::json::array({{{"parameter", "static_friction"}, {"low", 0.5}, {"high", 1.0}},
                             {{"parameter", "rolling_friction"}, {"low", 0.0}, {"high", 0.3}}});
  request["design"] = {{"type", "ccd"}, {"center_points", 1}};
  request["verification"] = {{"repeats", 2}};
  return request;
}

/// Seconds from one ISO 8601 UTC stamp of the server (with milliseconds) to a later one the same day.
inline double seconds_between(const std::string& from, const std::string& to) {
  const auto clock = [](const std::string& t) {
    return std::stod(t.substr(11, 2)) * 3600 + std::stod(t.substr(14, 2)) * 60 + std::stod(t.substr(17));
  };
  return clock(to) - clock(from);
}

/// A shell command's exit status (-1 when it did not exit).
inline int run_shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline nlohmann::json get(httplib::Client& c, const std::string& path) {
  const auto r = c.Get(path.c_str());
  REQUIRE(r);
  REQUIRE(r->status == 200);
  return nlohmann::json::parse(r->body);
}

inline bool final_state(const std::string& state) {
  return state == "succeeded" || state == "failed" || state == "cancelled";
}

// What must not change once it is so: the finished runs and when they finished.
inline std::map<std::int64_t, std::string> finished_runs(const std::string& db) {
  jobs::Store store(db);
  std::map<std::int64_t, std::string> out;
  for (const jobs::RunRow& r : store.runs_of(1)) {
    if (r.state == jobs::RunState::Succeeded) out[r.id] = r.finished_at;
  }
  return out;
}

// The job's result and surface without what a restart may change (timestamps, wall times).
inline nlohmann::json comparable(httplib::Client& c) {
  const nlohmann::json job = get(c, "/api/v1/jobs/1");
  const nlohmann::json surface = get(c, "/api/v1/jobs/1/surface");
  nlohmann::json out = {{"state", job.at("state")}, {"result", job.at("result")}, {"surface", surface}};
  for (const char* key : {"created_at", "started_at", "finished_at"}) out["surface"].erase(key);
  return out;
}

/// The small calibration run once on the worker threads, without interruption, in a folder of its own:
/// what an interrupted one must end as (comparable()). With `wall`, its wall time in s (job created to
/// finished, as the server stamps them).
inline nlohmann::json uninterrupted_calibration(const std::string& name, double* wall = nullptr) {
  ServiceDir dir(name);
  ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string());
  httplib::Client c("127.0.0.1", server.port());
  REQUIRE(c.Post("/api/v1/jobs", small_calibration().dump(), "application/json")->status == 201);
  REQUIRE(wait_for([&] { return final_state(get(c, "/api/v1/jobs/1").at("state")); }, 600));
  const nlohmann::json reference = comparable(c);
  REQUIRE(reference.at("state") == "succeeded");
  if (wall) {
    const nlohmann::json job = get(c, "/api/v1/jobs/1");
    *wall = seconds_between(job.at("created_at"), job.at("finished_at"));
  }
  return reference;
}

}  // namespace ballast::test

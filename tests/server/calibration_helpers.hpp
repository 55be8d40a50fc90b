#pragma once
// A small calibration for end-to-end tests that interrupt one (kills, a move to another machine), and what
// such a test compares with the uninterrupted run.
#include <cstdint>
#include <map>
#include <string>

#include "jobs/store.hpp"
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

}  // namespace ballast::test

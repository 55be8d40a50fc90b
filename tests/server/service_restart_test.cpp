// The service survives its process: SIGKILL mid-calibration, a new server on the same file finishes the
// job without running finished runs again, and a run cut off part way resumes from its checkpoint; cancel
// over HTTP; `ballast submit --wait` and `ballast status`.
#include <catch2/catch.hpp>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>

#include "cli/cli_test_support.hpp"
#include "jobs/data_folder.hpp"
#include "jobs/repose_runner.hpp"
#include "server_process.hpp"
#include "server_test_support.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

json get(httplib::Client& c, const std::string& path) {
  const auto r = c.Get(path.c_str());
  REQUIRE(r);
  REQUIRE(r->status == 200);
  return json::parse(r->body);
}

std::string post_job(httplib::Client& c, const json& request) {
  const auto r = c.Post("/api/v1/jobs", request.dump(), "application/json");
  REQUIRE(r);
  INFO(r->body);
  REQUIRE(r->status == 201);
  return json::parse(r->body).at("url");
}

}  // namespace

TEST_CASE("after SIGKILL a new server finishes the calibration and keeps the finished runs", "[e2e][restart]") {
  test::ServiceDir dir("e2e-restart");
  std::string url;
  std::map<std::int64_t, std::string> finished;  // run id -> finished_at before the kill
  {
    test::ServerProcess first(dir.db(), dir.data(), (dir.path / "first.log").string());
    httplib::Client c("127.0.0.1", first.port());
    json request = test::job_data("tiny_calibration.json");
    request["verification"] = {{"repeats", 2}};
    url = post_job(c, request);
    REQUIRE(test::wait_for([&] { return get(c, url).at("progress").at("runs_succeeded").get<int>() >= 3; }, 300));
    REQUIRE(test::wait_for([&] { return !get(c, url).at("progress").at("running").empty(); }, 30));
    first.stop(SIGKILL);
    // What the file says now, read through a server without workers.
  }
  {
    test::ServerProcess reader(dir.db(), dir.data(), (dir.path / "reader.log").string(), 0);
    httplib::Client c("127.0.0.1", reader.port());
    const json runs = get(c, url + "/runs").at("runs");
    for (const json& r : runs) {
      if (r.at("state") == "succeeded") finished[r.at("id").get<std::int64_t>()] = r.at("finished_at").get<std::string>();
    }
    UNSCOPED_INFO("runs after the kill: " << runs.dump());
    CHECK(get(c, url).at("state") == "running");
    CHECK(get(c, "/api/v1/health").at("running_runs") == 0);  // the dead server's runs went back to the queue
  }
  REQUIRE(finished.size() >= 3);
  test::ServerProcess second(dir.db(), dir.data(), (dir.path / "second.log").string());
  httplib::Client c("127.0.0.1", second.port());
  json job;
  REQUIRE(test::wait_for([&] {
    job = get(c, url);
    return job.at("state") != "running" && job.at("state") != "queued";
  }, 900));
  INFO(job.dump(2));
  REQUIRE(job.at("state") == "succeeded");
  CHECK(get(c, "/api/v1/jobs").at("total") == 1);  // not lost, not duplicated
  const json runs = get(c, url + "/runs").at("runs");
  CHECK(runs.size() == 17);
  int rerun = 0;
  for (const json& r : runs) {
    const auto it = finished.find(r.at("id").get<std::int64_t>());
    if (it != finished.end()) {
      CHECK(r.at("finished_at") == it->second);  // not run again
      CHECK(r.at("attempts") == 1);
    }
    rerun += r.at("attempts").get<int>() > 1;
  }
  CHECK(rerun >= 1);  // the runs the kill interrupted were taken again
  CHECK_THAT(second.log_text(), Catch::Contains("queued again") || Catch::Contains("listening"));
}

TEST_CASE("a run cut off by SIGKILL resumes from its checkpoint and gives the uninterrupted run's angle",
          "[e2e][restart][checkpoint]") {
  test::ServiceDir dir("e2e-checkpoint");
  std::string url;
  std::int64_t run_id = 0;
  {
    // A checkpoint at every look at the run, so that the kill below finds one.
    test::ServerProcess first(dir.db(), dir.data(), (dir.path / "first.log").string(), 1,
                              {"--checkpoint-interval", "0"});
    httplib::Client c("127.0.0.1", first.port());
    url = post_job(c, test::job_data("tiny_repose_job.json"));
    // Killed in the lift, past the fill: the resumed run must carry the fill's and the lift's state.
    REQUIRE(test::wait_for([&] {
      const json running = get(c, url).at("progress").at("running");
      if (running.empty() || running.at(0).at("phase") != "lift") return false;
      run_id = running.at(0).at("run_id").get<std::int64_t>();
      return true;
    }, 120));
    first.stop(SIGKILL);
  }
  const auto checkpoint = jobs::run_folder(dir.data(), run_id) / "checkpoint.bin";
  REQUIRE(std::filesystem::exists(checkpoint));

  test::ServerProcess second(dir.db(), dir.data(), (dir.path / "second.log").string(), 1);
  httplib::Client c("127.0.0.1", second.port());
  json job;
  REQUIRE(test::wait_for([&] {
    job = get(c, url);
    return job.at("state") != "running" && job.at("state") != "queued";
  }, 300));
  INFO(job.dump(2));
  REQUIRE(job.at("state") == "succeeded");
  const json run = get(c, "/api/v1/runs/" + std::to_string(run_id));
  CHECK(run.at("attempts") == 2);
  CHECK(run.at("result").at("checkpoint_resumes") == 1);
  CHECK_FALSE(std::filesystem::exists(checkpoint));

  // The same config run straight through, without checkpoints, in another data folder.
  test::ServiceDir other("e2e-checkpoint-reference");
  std::atomic<bool> stop{false};
  const jobs::RunOutcome straight =
      jobs::run_repose(run.at("input"), other.data(), 1, &stop, {}, jobs::ReposeRunSettings{0, -1.0});
  REQUIRE(straight.state == jobs::RunState::Succeeded);
  REQUIRE(straight.angle_deg);
  CHECK(run.at("angle_of_repose_deg").get<double>() == *straight.angle_deg);
  CHECK(run.at("result").at("steps") == json::parse(straight.result).at("steps"));
}

TEST_CASE("cancel over HTTP stops a running job within a second", "[e2e][cancel]") {
  test::ServiceDir dir("e2e-cancel");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 1);
  httplib::Client c("127.0.0.1", server.port());
  json request = test::job_data("tiny_repose_job.json");
  request["kind"] = "verification";
  request["repeats"] = 4;
  const std::string url = post_job(c, request);
  REQUIRE(test::wait_for([&] { return !get(c, url).at("progress").at("running").empty(); }, 60));
  const auto start = std::chrono::steady_clock::now();
  const auto r = c.Post((url + "/cancel").c_str());
  REQUIRE(r);
  CHECK(r->status == 200);
  CHECK(json::parse(r->body).at("state") == "cancelled");
  REQUIRE(test::wait_for([&] { return get(c, "/api/v1/health").at("running_runs") == 0; }, 1.0));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
  const json job = get(c, url);
  CHECK(job.at("state") == "cancelled");
  CHECK(job.at("progress").at("running").empty());
  CHECK(job.at("error") == "cancelled by request");
  const json runs = get(c, url + "/runs");  // named: a loop over a temporary's member would dangle
  REQUIRE_FALSE(runs.at("runs").empty());
  for (const json& run : runs.at("runs")) CHECK(run.at("state") == "cancelled");
  const auto again = c.Post((url + "/cancel").c_str());
  REQUIRE(again);
  CHECK(again->status == 409);
  CHECK(server.alive());
}

TEST_CASE("ballast submit --wait prints the optimum of a tiny calibration, ballast status the job", "[e2e][submit]") {
  test::ServiceDir dir("e2e-submit");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string());
  test::TempDir temp("service-submit");
  // Two factors on a face-centred composite with one centre point: 9 runs, then 2 verification runs.
  json request = test::job_data("tiny_calibration.json");
  request["factors"] = json::array({{{"parameter", "static_friction"}, {"low", 0.5}, {"high", 1.0}},
                                    {{"parameter", "rolling_friction"}, {"low", 0.0}, {"high", 0.3}}});
  request["design"] = {{"type", "ccd"}, {"center_points", 1}};
  request["selection"] = {{"candidates", "interaction"}};
  request["verification"] = {{"repeats", 2}};
  const std::string file = (temp.path / "calibration.json").string();
  std::ofstream(file) << request.dump(2);
  const test::Outcome out = test::run_ballast(temp, {"submit", file, "--wait", "--poll", "0.5", "--server", server.url()});
  INFO(out.err << out.out);
  REQUIRE(out.exit_code == 0);
  CHECK_THAT(out.out, Catch::Contains("optimum (") && Catch::Contains("static_friction=") &&
                          Catch::Contains("rolling_friction=") && Catch::Contains("verification: angles"));
  CHECK_THAT(out.err, Catch::Contains("submitted job 1"));

  const test::Outcome status = test::run_ballast(temp, {"status", "1", "--server", server.url()});
  REQUIRE(status.exit_code == 0);
  CHECK(json::parse(status.out).at("state") == "succeeded");
  const test::Outcome missing = test::run_ballast(temp, {"status", "7", "--server", server.url()});
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Contains("404") && Catch::Contains("job 7 does not exist"));

  std::ofstream(file) << R"({"kind": "repose", "parameters": {"restitution": 2}})";
  const test::Outcome bad = test::run_ballast(temp, {"submit", file, "--server", server.url()});
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("/parameters/restitution"));
}

// The real `ballast serve` (no workers: nothing runs) against hostile and careless input: bodies that are
// not what a client should send, and query parameters out of range. Each gets a 4xx naming the field and
// the reason, never a 500, and the server stays up. Also the `lab` form of a request over HTTP.
#include <catch2/catch.hpp>
#include <fstream>

#include "server_process.hpp"
#include "server_test_support.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

json problem_of(const httplib::Result& r, int status) {
  REQUIRE(r);
  INFO(r->body);
  REQUIRE(r->status == status);
  CHECK(r->get_header_value("Content-Type") == "application/problem+json");
  return json::parse(r->body);
}

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

}  // namespace

TEST_CASE("hostile bodies get 400 naming the field, never a 500, and the server stays up",
          "[server][input]") {
  test::ServiceDir dir("input-bodies");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0);
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(30, 0);
  const auto post = [&](const std::string& body) { return c.Post("/api/v1/jobs", body, "application/json"); };
  // body -> the pointer the problem must name
  const std::vector<std::pair<std::string, std::string>> cases = {
      // Nested deeper than any request needs: refused before anything recurses through them.
      {nested(200000), ""},
      {R"({"kind": "repose", "name": )" + nested(100000) + "}", ""},
      {R"({"kind": "repose", "unknown": )" + nested(100000) + "}", ""},
      {R"({"kind": "repose", "repose": {"materials": {"x": )" + nested(50000) + "}}}", ""},
      {R"({"kind": "repose", "name": ")" + std::string(150, '[') + R"(", "priority": 1e6})",
       "/priority"},                                           // in a string: not nesting
      {"{\"kind\": \"repose\", \"name\": \"\xff\xfe\"}", ""},  // not UTF-8
      {R"({"kind": "repose", "priority": 1e999})", ""},
      {R"({"kind": "repose", "repose": {"seed": 1e300}})", "/repose/seed"},
      {R"({"kind": "calibration", "design": {"seed": -1}})", "/design/seed"},
      {R"({"kind": "verification", "repeats": "three"})", "/repeats"},
      {R"({"kind": "verification", "repeats": 100000})", "/repeats"},
      {R"({"kind": "calibration", "design": {"replicates": 1000000}})", "/design/replicates"},
      {R"({"kind": "calibration", "factors": [{"parameter": "restitution", "low": 0.5, "high": 1.5},
           {"parameter": "static_friction", "low": 0.5, "high": 1}, {"parameter": "rolling_friction", "low": 0, "high": 0.3}]})",
       "/factors/0"},
      {R"({"kind": "repose", "repose": {"shape": {"stl": "/etc/passwd"}}})", "/repose/shape/stl"},
      {R"({"kind": "repose", "repose": {"shape": {"stl": "a\u0000/../../x.stl"}}})", "/repose/shape/stl"},
      {R"({"kind": "repose", "repose": {"templates": {"t": {"stl": ""}}, "shape": "t"}})",
       "/repose/templates/t/stl"},
      {R"({"kind": "verification", "lab": {"units": "cm", "tests": [{"H": 30, "L": [35]}, {"H": 30, "L": [35]}]}})",
       "/lab/tests"},
      {R"({"kind": "verification", "lab": {"units": "cm", "tests": [{"H": 30, "L": [35, 36]}, {"H": 31}]}})",
       "/lab/tests/1"},
      {R"({"kind": "verification", "lab": {"units": "cm", "tests": []}, "target": {"mean_deg": 40}})",
       "/lab/tests"},
  };
  for (const auto& [body, pointer] : cases) {
    INFO(body.substr(0, 160));
    const json p = problem_of(post(body), 400);
    REQUIRE(p.at("errors").size() >= 1);
    CHECK(p.at("errors").at(0).at("pointer") == pointer);
    CHECK_FALSE(p.at("errors").at(0).at("detail").get<std::string>().empty());
    REQUIRE(server.alive());
  }
  const auto health = c.Get("/api/v1/health");
  REQUIRE(health);
  CHECK(health->status == 200);
  CHECK(json::parse(c.Get("/api/v1/jobs")->body).at("total") == 0);  // nothing refused was stored
}

TEST_CASE("job lists page within limits, and a bad query parameter is named", "[server][input]") {
  test::ServiceDir dir("input-paging");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0);
  httplib::Client c("127.0.0.1", server.port());
  const json repose = test::job_data("tiny_repose_job.json");
  for (int i = 0; i < 3; ++i)
    REQUIRE(c.Post("/api/v1/jobs", repose.dump(), "application/json")->status == 201);
  json verification = repose;
  verification["kind"] = "verification";
  REQUIRE(c.Post("/api/v1/jobs", verification.dump(), "application/json")->status == 201);

  const auto page = [&](const std::string& query) {
    const auto r = c.Get(("/api/v1/jobs" + query).c_str());
    REQUIRE(r);
    INFO(r->body);
    REQUIRE(r->status == 200);
    return json::parse(r->body);
  };
  json p = page("?limit=2");
  CHECK(p.at("total") == 4);
  REQUIRE(p.at("jobs").size() == 2);
  CHECK(p.at("jobs").at(0).at("id") == 4);  // newest first
  p = page("?limit=2&offset=2");
  REQUIRE(p.at("jobs").size() == 2);
  CHECK(p.at("jobs").at(1).at("id") == 1);
  CHECK(page("?offset=10").at("jobs").empty());
  CHECK(page("?kind=repose").at("total") == 3);
  CHECK(page("?kind=verification&state=queued").at("total") == 1);
  CHECK(page("?limit=500").at("jobs").size() == 4);

  for (const std::string query : {"limit=0", "limit=501", "limit=abc", "limit=", "limit=2.5", "offset=-1",
                                  "limit=99999999999999999999"}) {
    INFO(query);
    const json problem = problem_of(c.Get(("/api/v1/jobs?" + query).c_str()), 400);
    CHECK(problem.at("errors").at(0).at("parameter") == query.substr(0, query.find('=')));
    CHECK_THAT(problem.at("detail").get<std::string>(), Catch::Contains("whole number"));
  }
  CHECK(problem_of(c.Get("/api/v1/jobs?state=done"), 400).at("errors").at(0).at("parameter") == "state");
  CHECK(problem_of(c.Get("/api/v1/jobs?kind=sculpture"), 400).at("errors").at(0).at("parameter") == "kind");
  CHECK(server.alive());
}

TEST_CASE("over HTTP a request gives raw lab data instead of a target, and gets them back",
          "[server][input]") {
  test::ServiceDir dir("input-lab");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0);
  httplib::Client c("127.0.0.1", server.port());
  std::ifstream in(std::string(BALLAST_TEST_DATA) + "/../../examples/lab_table2.json");
  const json lab = json::parse(in);
  json request = test::job_data("tiny_calibration.json");
  request["lab"] = lab;
  const auto posted = c.Post("/api/v1/jobs", request.dump(), "application/json");
  REQUIRE(posted);
  INFO(posted->body);
  REQUIRE(posted->status == 201);
  const auto r = c.Get(json::parse(posted->body).at("url").get<std::string>().c_str());
  REQUIRE(r);
  const json job = json::parse(r->body);
  // The target the service made of them: Eqs. 2-7 on the raw values (the paper prints 39.78 +- 1.27).
  const json target = job.at("request").at("target");
  CHECK(target.at("source") == "lab");
  CHECK(target.at("mean_deg").get<double>() == Approx(39.80).margin(0.005));
  CHECK(target.at("tolerance_deg").get<double>() == Approx(1.26).margin(0.005));
  CHECK(job.at("request").at("lab") == lab);
  // Both at once is refused, naming the one to drop.
  request["target"] = {{"mean_deg", 40}};
  const json both = problem_of(c.Post("/api/v1/jobs", request.dump(), "application/json"), 400);
  CHECK(both.at("errors").at(0).at("pointer") == "/target");
}

// The real `ballast serve` (no workers: nothing runs) against hostile and careless input: bodies that are
// not what a client should send, and query parameters out of range. Each gets a 4xx naming the field and
// the reason, never a 500, and the server stays up; a catalogue of bad requests of every kind (methods,
// ids, sizes, content types, limits), each with its status; nothing partial stored, memory bounded. Also the
// `lab` form of a request over HTTP.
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

TEST_CASE("a catalogue of bad requests: each gets its status and names its field; nothing partial is stored",
          "[server][input]") {
  test::ServiceDir dir("input-catalogue");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0);
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(30, 0);
  // One job that is accepted (no worker takes it), for the requests about a job that exists.
  const auto created =
      c.Post("/api/v1/jobs", test::job_data("tiny_repose_job.json").dump(), "application/json");
  REQUIRE(created);
  REQUIRE(created->status == 201);
  const auto rss_kb = [&] {
    std::ifstream status("/proc/" + std::to_string(server.pid()) + "/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    }
    return 0L;
  };
  const long rss_before = rss_kb();

  struct Bad {
    std::string method, path, body, media_type;
    int status;
    std::string names;  // in the first error's pointer, or else in the detail
  };
  const std::string big(9u << 20, ' ');
  const std::vector<Bad> cases = {
      {"POST", "/api/v1/jobs", R"({"kind": "repose",)", "application/json", 400, ""},
      {"POST", "/api/v1/jobs", R"({"kind": "rep)", "application/json", 400, ""},
      {"POST", "/api/v1/jobs", R"({"kind": "repose"})", "text/plain", 415, "application/json"},
      {"POST", "/api/v1/jobs", R"({"kind": "repose", "priority": NaN})", "application/json", 400, ""},
      {"POST", "/api/v1/jobs", "{\"kind\": \"repose\", \"name\": \"" + big + "\"}", "application/json", 413,
       "bytes"},
      {"POST", "/api/v1/jobs", R"({"kind": "repose", "colour": "red"})", "application/json", 400, "colour"},
      {"POST", "/api/v1/jobs", R"({"kind": "lateral"})", "application/json", 400, "/kind"},
      {"POST", "/api/v1/jobs", R"({"kind": "repose", "parameters": {"restitution": 1.5}})",
       "application/json", 400, "/parameters/restitution"},
      {"POST", "/api/v1/jobs",
       R"({"kind": "calibration", "factors": [{"parameter": "restitution", "low": 0.9, "high": 0.5},
           {"parameter": "static_friction", "low": 0.5, "high": 1}, {"parameter": "rolling_friction", "low": 0, "high": 0.3}]})",
       "application/json", 400, "/factors/0"},
      {"POST", "/api/v1/jobs", R"({"kind": "repose", "repose": {"cylinder": {"diameter": 0.03}}})",
       "application/json", 400, "/repose/cylinder"},
      {"POST", "/api/v1/jobs",
       R"({"kind": "repose", "repose": {"cylinder": {"diameter": 20, "height": 50}}})", "application/json",
       400, "/repose"},
      {"POST", "/api/v1/jobs",
       R"({"kind": "repose", "repose": {"shape": "sphere", "grading": {"sieve_sizes": [0.0001, 0.0002],
           "passing_pct": [0, 100], "source": "too fine"}}})",
       "application/json", 400, "/repose"},
      {"POST", "/api/v1/jobs", R"({"kind": "repose", "repose": {"cylinder": {"lift_speed": -0.01}}})",
       "application/json", 400, "/repose/cylinder/lift_speed"},
      {"POST", "/api/v1/jobs", R"({"kind": "repose", "repose": {"shape": {"stl": "../../etc/passwd"}}})",
       "application/json", 400, "/repose/shape/stl"},
      {"POST", "/api/v1/jobs", R"([1, 2, 3])", "application/json", 400, ""},
      {"POST", "/api/v1/jobs", R"({"kind": "verification", "repeats": 1})", "application/json", 400,
       "/repeats"},
      {"GET", "/api/v1/jobs/999", "", "", 404, "999"},
      {"GET", "/api/v1/jobs/-1", "", "", 404, ""},
      {"GET", "/api/v1/runs/999", "", "", 404, "999"},
      {"POST", "/api/v1/jobs/999/cancel", "", "application/json", 404, "999"},
      {"GET", "/api/v1/jobs/1/surface", "", "", 409, ""},
      {"GET", "/api/v1/jobs?limit=-1", "", "", 400, "limit"},
      {"GET", "/api/v1/jobs/1/runs.csv?stage=bogus", "", "", 400, "stage"},
      {"GET", "/api/v1/jobs/../../../etc/passwd", "", "", 404, ""},
      {"DELETE", "/api/v1/jobs/1", "", "", 405, ""},
      {"PUT", "/api/v1/jobs", "{}", "application/json", 405, ""},
  };
  for (const Bad& bad : cases) {
    INFO(bad.method << " " << bad.path << " " << bad.body.substr(0, 120));
    httplib::Result r = bad.method == "GET"      ? c.Get(bad.path.c_str())
                        : bad.method == "DELETE" ? c.Delete(bad.path.c_str())
                        : bad.method == "PUT"    ? c.Put(bad.path.c_str(), bad.body, bad.media_type.c_str())
                                                 : c.Post(bad.path.c_str(), bad.body, bad.media_type.c_str());
    REQUIRE(r);
    INFO(r->body.substr(0, 400));
    CHECK(r->status == bad.status);
    CHECK(r->get_header_value("Content-Type") == "application/problem+json");
    if (r->status == 405) CHECK_FALSE(r->get_header_value("Allow").empty());
    const json p = json::parse(r->body, nullptr, false);
    REQUIRE_FALSE(p.is_discarded());
    const std::string pointer = p.contains("errors") && !p["errors"].empty()
                                    ? p["errors"][0].value("pointer", p["errors"][0].value("parameter", ""))
                                    : "";
    const std::string detail = p.value("detail", "");
    CHECK_THAT(pointer + " | " + detail, Catch::Contains(bad.names));
    REQUIRE(server.alive());
  }
  // Cancelling twice: 200, then 409.
  CHECK(c.Post("/api/v1/jobs/1/cancel", "", "application/json")->status == 200);
  CHECK(c.Post("/api/v1/jobs/1/cancel", "", "application/json")->status == 409);
  // The accepted job and nothing else; the server answers and its memory has not grown with the refusals.
  CHECK(json::parse(c.Get("/api/v1/jobs")->body).at("total") == 1);
  CHECK(c.Get("/api/v1/health")->status == 200);
  const long rss_after = rss_kb();
  INFO("resident memory " << rss_before << " kB before, " << rss_after << " kB after");
  CHECK(rss_after < rss_before + 64 * 1024);  // a 9 MB body was among them
}

// The one mapping from errors to HTTP statuses, and request validation with the pointer of the bad value.
#include <catch2/catch.hpp>

#include "jobs/errors.hpp"
#include "scene/json_fields.hpp"
#include "server/problem.hpp"
#include "server/request_validation.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

template <typename Throw>
server::Problem problem_of(Throw thrower) {
  try {
    thrower();
  } catch (...) {
    return server::problem_from_current_exception();
  }
  FAIL("nothing was thrown");
  return {};
}

server::Problem validation_problem(const std::string& body) {
  return problem_of([&] { server::validate_job_request(body); });
}

}  // namespace

TEST_CASE("each kind of error gets its status, and a pointer when it has one", "[server][problem]") {
  const auto bad = problem_of([] { throw jobs::RequestError("/factors/0/high", "must be greater than low"); });
  CHECK(bad.status == 400);
  CHECK(bad.errors.at(0).at("pointer") == "/factors/0/high");
  CHECK(bad.to_json().at("detail") == "/factors/0/high: must be greater than low");
  CHECK(problem_of([] { throw scene::SceneFileError("/repose/seed", "too small"); }).status == 400);
  CHECK(problem_of([] { throw jobs::NotFound("job 3 does not exist"); }).status == 404);
  CHECK(problem_of([] { throw jobs::Conflict("job 3 is already succeeded"); }).status == 409);
  CHECK(problem_of([] { throw jobs::StoreError("disk I/O error"); }).status == 503);
  CHECK(problem_of([] { throw std::logic_error("bug"); }).status == 500);
  const json doc = server::problem_for_status(413, "/api/v1/jobs", 1024).to_json();
  CHECK(doc.at("status") == 413);
  CHECK_THAT(doc.at("detail").get<std::string>(), Catch::Contains("1024 bytes"));
  CHECK(doc.at("type").get<std::string>().find("payload-too-large") != std::string::npos);
}

TEST_CASE("bad job requests are refused naming the field", "[server][validation]") {
  CHECK(validation_problem("{\"kind\": ").title == "Malformed JSON");
  CHECK(validation_problem("[1, 2]").status == 400);
  CHECK(validation_problem(R"({"kind": "sculpture"})").errors.at(0).at("pointer") == "/kind");
  CHECK_THAT(validation_problem(R"({"kind": "sculpture"})").detail, Catch::Contains("repose, verification, calibration"));
  CHECK(validation_problem(R"({"name": "x"})").errors.at(0).at("pointer") == "");
  CHECK_THAT(validation_problem(R"({"name": "x"})").detail, Catch::Contains("kind"));
  CHECK(validation_problem(R"({"kind": "repose", "parameters": {"restitution": 2}})").errors.at(0).at("pointer") ==
        "/parameters/restitution");
  // A misspelt name points at its object (scene::SchemaValidator's rule) and the reason names it.
  const auto misspelt = validation_problem(R"({"kind": "repose", "repose": {"cylindr": {}}})");
  CHECK(misspelt.errors.at(0).at("pointer") == "/repose");
  CHECK_THAT(misspelt.detail, Catch::Contains("'cylindr'"));
  CHECK(validation_problem(R"({"kind": "calibration", "design": {"replicates": 0}})").errors.at(0).at("pointer") ==
        "/design/replicates");
  CHECK(validation_problem(R"({"kind": "verification", "lab": {"units": "inch", "tests": []}})")
            .errors.at(0)
            .at("pointer")
            .get<std::string>()
            .rfind("/lab", 0) == 0);
  CHECK(validation_problem(R"({"kind": "repose", "repose": {"cylinder": {"diameter": -1}}})").errors.at(0).at("pointer") ==
        "/repose/cylinder/diameter");
  // A good request passes and comes back with its defaults.
  const jobs::JobRequest ok = server::validate_job_request(R"({"kind": "verification", "repeats": 4})");
  CHECK(ok.verification.repeats == 4);
  CHECK(ok.full.at("target").at("mean_deg") == 39.78);
}

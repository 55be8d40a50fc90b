#include <catch2/catch.hpp>

#include "jobs/errors.hpp"
#include "jobs/job_request.hpp"
#include "jobs/pipeline.hpp"
#include "jobs_test_support.hpp"

using namespace ballast::jobs;
using nlohmann::json;

TEST_CASE("a bare calibration gets Table 1, a Box-Behnken of 15 runs and the paper's target", "[jobs][request]") {
  const JobRequest r = normalise_request(json{{"kind", "calibration"}});
  REQUIRE(r.factors.size() == 3);
  CHECK(r.factors[0].parameter == "restitution");
  CHECK(r.factors[0].low == 0.5);
  CHECK(r.factors[0].high == 1.0);
  CHECK(r.factors[2].parameter == "rolling_friction");
  CHECK(r.factors[2].high == 0.3);
  CHECK(r.target.mean_deg == 39.78);
  CHECK(r.target.tolerance_deg == 1.27);
  CHECK(r.full["design"]["type"] == "bbd");
  CHECK(r.full["selection"]["alpha"] == 0.1);
  CHECK(planned_run_count(r) == 15 + 3);
  const auto runs = first_stage_runs(r);
  REQUIRE(runs.size() == 15);
  // Every run carries its full repose config with its parameters and seed.
  for (const RunPlan& p : runs) {
    const json input = json::parse(p.input);
    CHECK(input["parameters"] == json::parse(p.parameters));
    CHECK(input["seed"] == p.seed);
  }
}

TEST_CASE("replicates are runs of their own with different seeds", "[jobs][request]") {
  const JobRequest r = normalise_request(json{{"kind", "calibration"}, {"design", {{"replicates", 2}, {"center_points", 1}}}});
  const auto runs = first_stage_runs(r);
  REQUIRE(runs.size() == 26);
  CHECK(runs[0].parameters == runs[1].parameters);
  CHECK(runs[0].seed != runs[1].seed);
  CHECK(json::parse(runs[1].point)["replicate"] == 2);
}

TEST_CASE("raw lab data become the target: mean within the standard error", "[jobs][request]") {
  json lab = {{"units", "cm"},
              {"tests", {{{"H", 30.0}, {"L", {35.0, 36.0}}}, {{"H", 31.0}, {"L", {34.0, 37.0}}}, {{"H", 29.0}, {"L", {36.0, 35.0}}}}}};
  const JobRequest r = normalise_request(json{{"kind", "verification"}, {"lab", lab}});
  CHECK(r.target.source == "lab");
  CHECK(r.target.lab_angles_deg.size() == 3);
  CHECK(r.target.mean_deg > 39.0);
  CHECK(r.target.mean_deg < 41.5);
  // The equivalence margin defaults to the lab's own spread.
  CHECK(r.verification.margin_deg == Approx(*r.target.lab_sd_deg));
  // Stored and read back, the request is the same.
  const JobRequest again = stored_request(r.full.dump());
  CHECK(again.target.mean_deg == r.target.mean_deg);
  CHECK(again.full == r.full);
}

TEST_CASE("what a schema cannot check is refused with the pointer", "[jobs][request]") {
  const auto pointer_of = [](const json& doc) {
    try {
      normalise_request(doc);
    } catch (const RequestError& e) {
      return e.pointer();
    }
    return std::string("(accepted)");
  };
  CHECK(pointer_of({{"kind", "calibration"}, {"factors", {{{"parameter", "restitution"}, {"low", 0.8}, {"high", 0.5}}}}}) ==
        "/factors/0/high");
  CHECK(pointer_of({{"kind", "calibration"},
                    {"factors", {{{"parameter", "restitution"}, {"low", 0.5}, {"high", 0.8}},
                                 {{"parameter", "restitution"}, {"low", 0.5}, {"high", 0.8}}}}}) == "/factors/1/parameter");
  CHECK(pointer_of({{"kind", "calibration"}, {"factors", {{{"parameter", "restitution"}, {"low", 0.5}, {"high", 0.8}}}}}) ==
        "/design/type");
  CHECK(pointer_of({{"kind", "verification"}, {"target", {{"mean_deg", 40}}}, {"lab", {{"units", "m"}}}}) == "/target");
  CHECK(pointer_of({{"kind", "repose"}, {"repose", {{"shape", "no_such_stone"}}}}).rfind("/repose", 0) == 0);
  CHECK(pointer_of({{"kind", "calibration"}, {"verification", {{"repeats", 1}}}}) == "/verification/repeats");
}

TEST_CASE("a lateral request keeps its config, takes the job's parameters and names a bad field", "[jobs][request][lateral]") {
  const JobRequest r = normalise_request({{"kind", "lateral"},
                                          {"parameters", {{"static_friction", 0.6}}},
                                          {"lateral", {{"seed", 4}, {"push", {{"speed", 0.002}}}}}});
  CHECK(r.kind == JobKind::Lateral);
  CHECK(r.full["lateral"]["push"]["speed"] == 0.002);
  CHECK_FALSE(r.full.contains("repose"));
  CHECK(base_seed(r) == 4);
  const json config = lateral_run_config(r, r.parameters, 4);
  CHECK(config["parameters"]["static_friction"] == 0.6);
  CHECK(config["parameters"]["restitution"] == 0.72);  // the paper's optimum for what the job does not give
  CHECK(planned_run_count(r) == 1);
  CHECK(first_stage(JobKind::Lateral) == "single");
  CHECK(stored_request(r.full.dump()).full == r.full);
  try {
    normalise_request({{"kind", "lateral"}, {"lateral", {{"bed", {{"sleeper_spacing", 0.3}}}}}});
    FAIL("accepted a bed whose sleepers leave no crib");
  } catch (const RequestError& e) {
    CHECK(e.pointer() == "/lateral/bed/sleeper_spacing");
  }
}

TEST_CASE("a lateral request's measured rounds are checked at submission and go into its run's input",
          "[jobs][request][lateral]") {
  const json rounds = {{"units", "mm"},
                       {"force_units", "kN"},
                       {"tests", {{{"kind", "lateral"}, {"displacement", {0.5, 2.0}}, {"force", {4.0, 8.5}}}}}};
  const JobRequest r = normalise_request({{"kind", "lateral"}, {"lateral", json::object()}, {"measured", rounds}});
  CHECK(r.full.at("measured") == rounds);
  CHECK(stored_request(r.full.dump()).measured == rounds);
  const json input = json::parse(lateral_stage_runs(r, r.parameters).at(0).input);
  CHECK(input.at("measured") == rounds);
  json falling = rounds;
  falling["tests"][0]["displacement"] = {2.0, 0.5};
  try {
    normalise_request({{"kind", "lateral"}, {"lateral", json::object()}, {"measured", falling}});
    FAIL("accepted a round whose displacements fall");
  } catch (const RequestError& e) {
    CHECK(e.pointer() == "/measured/tests/0/displacement/1");
  }
  try {
    normalise_request({{"kind", "repose"}, {"measured", rounds}});
    FAIL("accepted rounds without a lateral test");
  } catch (const RequestError& e) {
    CHECK(e.pointer() == "/measured");
  }
}

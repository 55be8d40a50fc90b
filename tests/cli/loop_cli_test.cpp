// `ballast synth` and `ballast loop` end to end on tiny heaps (about a hundred spheres in a 100 x 100 mm
// tube): engine-made data with an undeclared floor friction are found beyond the noise and the floor friction
// is named among the catalogue's four candidates; clean data are within the noise and nothing is named.
// The expectation comes from the model itself: a floor friction of 0.25 instead of the declared 0.52 lets
// the heap's foot spread, measured here at about 1 cm lower H on a 6 cm heap (0.3 cm standard error per
// condition); a floor friction of 0.1 flattens these heaps below the heap rule's two particle sizes.
#include <catch2/catch.hpp>

#include "cli_test_support.hpp"

using namespace ballast::test;

namespace {

json tiny_declared() {
  json t = json::parse(read_text(kData + "/jobs/tiny_repose.json"));
  t.erase("seed");
  t.erase("threads");
  return t;
}

json synth_and_loop(const TempDir& temp, const std::string& name, const json& actual) {
  const std::string data = (temp.path / (name + ".json")).string(),
                    report = (temp.path / (name + "-report.json")).string();
  const Outcome synth = run_ballast(
      temp, {"synth", "--declared", tiny_declared().dump(), "--condition",
             R"({"cylinder": {"lift_speed": 0.05}})", "--condition", R"({"cylinder": {"lift_speed": 0.1}})",
             "--actual", actual.dump(), "--replicates", "5", "--units", "mm", "--round", "1", "--out", data});
  INFO(synth.err);
  REQUIRE(synth.exit_code == 0);
  const json set = json::parse(read_text(data));
  CHECK(set.at("tests").size() == 10);
  CHECK(set.at("synthetic").at("actual") == actual);
  const Outcome loop = run_ballast(temp, {"loop", data, "--seeds", "5", "--json", report});
  INFO(loop.out << loop.err);
  REQUIRE(loop.exit_code == 0);
  return json::parse(read_text(report));
}

bool beyond(const json& report, const std::string& kind, const std::string& observable) {
  for (const json& t : report.at("tests")) {
    if (t.at("kind") == kind && t.at("observable") == observable) return t.at("beyond_noise").get<bool>();
  }
  return false;
}

}  // namespace

TEST_CASE("the loop finds an undeclared floor friction beyond the noise, and clean data within it",
          "[loop][e2e]") {
  TempDir temp("loop");
  const json floor = synth_and_loop(temp, "floor", {{"floor", {{"static_friction", 0.25}}}});
  CHECK(floor.at("beyond_noise") == true);
  CHECK(beyond(floor, "bias", "height_m"));
  CHECK(floor.at("conditions").size() == 2);
  CHECK(floor.at("conditions").at(1).at("name") == "cylinder/lift_speed = 0.1");
  CHECK(floor.at("tests").size() == 9);  // bias, a lift-speed trend and scatter, for three observables
  // The comparison names the floor's friction among the four candidates, with the true 0.25 in its interval,
  // and the model with it predicts the held-out conditions far better than without.
  const json& comparison = floor.at("comparison");
  INFO(comparison.dump(2));
  CHECK(comparison.at("named") == "floor friction");
  const json& named = comparison.at("candidates").at(0);
  REQUIRE(named.at("pointer") == "/floor/static_friction");
  CHECK(named.at("interval").at(0).get<double>() <= 0.25);
  CHECK(named.at("interval").at(1).get<double>() >= 0.25);
  CHECK(named.at("held_out_chi2_after").get<double>() < 0.5 * named.at("held_out_chi2_before").get<double>());
  CHECK(floor.at("effect_added").at("knob").at("pointer") == "/floor/static_friction");
  CHECK(floor.at("cost").at("runs") == 100);  // 10 predictions, 4 knobs x 2 levels x 10, 10 confirmations

  const json clean = synth_and_loop(temp, "clean", json::object());
  CHECK(clean.at("beyond_noise") == false);
  for (const json& t : clean.at("tests")) CHECK(t.at("p_holm").get<double>() >= 0.05);
  CHECK(clean.at("comparison").at("named").is_null());
  CHECK_THAT(clean.at("comparison").at("verdict").get<std::string>(), Catch::Contains("no missing effect"));
  CHECK(clean.at("effect_added").is_null());
}

TEST_CASE("loop and synth refuse bad input by name", "[loop]") {
  TempDir temp("loop-bad");
  const std::string data = (temp.path / "bad.json").string();
  std::ofstream(data)
      << R"({"units": "cm", "tests": [{"H": 5, "L": [10, 11, 12, 13], "conditions": {"cylinder": {"lift_speed": 0}}}]})";
  const Outcome speed = run_ballast(temp, {"loop", data});
  CHECK(speed.exit_code == 2);
  CHECK_THAT(speed.err, Catch::Contains("/tests/0/conditions/cylinder/lift_speed"));
  const Outcome seeds =
      run_ballast(temp, {"loop", kData + "/../../examples/lab_table2.json", "--seeds", "1"});
  CHECK(seeds.exit_code == 2);
  CHECK_THAT(seeds.err, Catch::Contains("--seeds"));
  // A knob whose configs the engine refuses stops the loop before its first run, naming the knob and field.
  const Outcome patch = run_ballast(temp, {"loop", kData + "/../../examples/lab_table2.json", "--seeds", "2",
                                           "--no-catalogue", "--knob", R"(backwards={"cylinder":{"lift_speed":-0.01}})"});
  CHECK(patch.exit_code == 2);
  CHECK_THAT(patch.err, Catch::Contains("knob backwards at 1") && Catch::Contains("/cylinder/lift_speed"));
  CHECK_THAT(patch.err, !Catch::Contains("run 1 of"));
  const Outcome out = run_ballast(temp, {"synth", "--replicates", "2"});
  CHECK(out.exit_code == 2);
  CHECK_THAT(out.err, Catch::Contains("--out"));
  const Outcome test = run_ballast(temp, {"synth", "--test", "triaxial", "--out", data});
  CHECK(test.exit_code == 2);
  CHECK_THAT(test.err, Catch::Contains("--test is repose or lateral"));
}

TEST_CASE("synth makes lateral rounds as a field crew reads them, and the loop reads them back", "[loop][lateral]") {
  // One push of the test suite's tiny bed (2 mm at 20 mm/s), read every 0.5 mm and rounded to 0.1 N.
  TempDir temp("synth-lateral");
  json bed = json::parse(read_text(kData + "/jobs/tiny_lateral_job.json")).at("lateral");
  bed.erase("seed");
  bed.erase("threads");
  const std::string data = (temp.path / "rounds.json").string();
  const Outcome synth = run_ballast(temp, {"synth", "--test", "lateral", "--declared", bed.dump(), "--replicates", "1",
                                           "--round", "0.1", "--jobs", "1", "--out", data});
  INFO(synth.err);
  REQUIRE(synth.exit_code == 0);
  const json set = json::parse(read_text(data));
  CHECK(set.at("units") == "mm");
  CHECK(set.at("force_units") == "N");
  REQUIRE(set.at("tests").size() == 1);
  const json& round = set.at("tests").at(0);
  CHECK(round.at("kind") == "lateral");
  CHECK(round.at("displacement") == json({0.5, 1.0, 1.5, 2.0}));
  for (const json& f : round.at("force")) {
    const double tenths = f.get<double>() * 10.0;
    CHECK(tenths == Approx(std::round(tenths)).margin(1e-9));
    CHECK(f.get<double>() > 0.0);
  }
  // A single round cannot give the laboratory's scatter: the loop refuses it by name before any run.
  const Outcome loop = run_ballast(temp, {"loop", data, "--seeds", "2"});
  CHECK(loop.exit_code == 2);
  CHECK_THAT(loop.err, Catch::Contains("/tests: no condition has two tests"));
  CHECK_THAT(loop.err, !Catch::Contains("run 1 of"));
}

TEST_CASE("the loop takes its model from an exported calibration, its factors tied by the surface",
          "[loop][e2e]") {
  // An export as scripts/export-job writes one for a finished calibration of the tiny heaps, its surface
  // angle = 30 + 10 A - 20 C (actual units; A restitution, C rolling friction), its optimum below.
  TempDir temp("loop-calibration");
  const fs::path export_dir = temp.path / "calibration";
  fs::create_directories(export_dir);
  const json optimum = {{"restitution", 0.6}, {"static_friction", 0.75}, {"rolling_friction", 0.2}};
  const json request = json::parse(read_text(kData + "/jobs/tiny_calibration.json"));
  std::ofstream(export_dir / "job.json")
      << json{{"id", 7}, {"kind", "calibration"}, {"state", "succeeded"}, {"name", "tiny"}, {"priority", 0},
              {"stage", "verification"}, {"request", request}, {"created_at", "2026-12-22T00:00:00Z"},
              {"started_at", nullptr}, {"finished_at", nullptr}, {"error", nullptr},
              {"result", {{"parameters", optimum}}}, {"engine_version", "test"}}
             .dump();
  std::ofstream(export_dir / "runs.json") << "[]";
  std::ofstream(export_dir / "surface.json")
      << json{{"response", "angle_of_repose_deg"},
              {"terms", {"1", "A", "C"}},
              {"coefficients", {{"actual", {{"1", {{"estimate", 30.0}}}, {"A", {{"estimate", 10.0}}},
                                            {"C", {{"estimate", -20.0}}}}}}},
              {"anova", json::object()}, {"statistics", json::object()}, {"selection", json::object()},
              {"optimum", json::object()}, {"grids", json::object()}, {"factors", json::array()},
              {"runs", json::array()}, {"warnings", json::array()}, {"created_at", "2026-12-22T00:00:00Z"},
              {"engine_version", "test"}}
             .dump();
  const std::string data = (temp.path / "data.json").string(), report = (temp.path / "report.json").string();
  std::ofstream(data) << R"({"units": "cm", "tests": [{"test": 1, "H": 5.0, "L": [9.0, 10.0, 9.5, 10.5]},
                                                      {"test": 2, "H": 5.5, "L": [9.5, 10.0, 10.0, 10.5]}]})";
  // The rolling friction's own narrower range: towards the calibration's limit of 0 these heaps roll away.
  const Outcome loop = run_ballast(temp, {"loop", data, "--calibration", export_dir.string(), "--free",
                                          "/parameters/rolling_friction=0.15:0.3", "--seeds", "2",
                                          "--no-catalogue", "--json", report});
  INFO(loop.out << loop.err);
  REQUIRE(loop.exit_code == 0);
  const json r = json::parse(read_text(report));
  CHECK(r.at("model").at("parameters") == optimum);
  CHECK(r.at("calibration").at("job") == 7);
  const json& gradient = r.at("calibration").at("free_surface").at("gradient");
  CHECK(gradient.at("/parameters/restitution") == 10.0);
  CHECK(gradient.at("/parameters/static_friction") == 0.0);
  CHECK(gradient.at("/parameters/rolling_friction") == -20.0);
  const json& free = r.at("comparison").at("free");
  REQUIRE(free.size() == 3);  // the calibration's three factors, within its limits
  CHECK(free.at(0).at("pointer") == "/parameters/rolling_friction");
  CHECK(free.at(0).at("range") == json({0.15, 0.3}));
  CHECK(free.at(0).at("surface_gradient") == -20.0);
  CHECK(free.at(1).at("pointer") == "/parameters/restitution");
  CHECK(free.at(1).at("surface_gradient") == 10.0);
  CHECK_THAT(r.at("comparison").at("free_moves").get<std::string>(), Catch::Contains("solution set"));

  const Outcome both = run_ballast(temp, {"loop", data, "--calibration", export_dir.string(), "--model", "{}"});
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.err, Catch::Contains("not both"));
  const Outcome missing = run_ballast(temp, {"loop", data, "--calibration", (temp.path / "none").string()});
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Contains("--calibration"));
}

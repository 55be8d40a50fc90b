// Measured data sets: a lab_repose file is a data set of one condition; tests that declare the same
// conditions are replicates; bad sets are refused at the offending field.
#include "scene/measured_data.hpp"

#include <catch2/catch.hpp>

#include "scene/json_fields.hpp"

using namespace ballast::scene;
using nlohmann::json;

namespace {

json three_speeds() {
  json tests = json::array();
  for (double speed : {0.01, 0.04, 0.1}) {
    for (int k = 0; k < 2; ++k) {
      tests.push_back({{"H", 30.0 - 20.0 * speed - k},
                       {"L", {36.0, 37.0, 38.0, 39.0}},
                       {"conditions", {{"cylinder", {{"lift_speed", speed}}}}}});
    }
  }
  return {{"units", "cm"}, {"declared", {{"floor", {{"static_friction", 0.52}}}}}, {"tests", tests}};
}

std::string refusal(const json& doc) {
  try {
    parse_measured_data(doc, ".");
  } catch (const SceneFileError& error) {
    return error.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("a lab_repose file is a measured data set of one condition", "[measured]") {
  const MeasuredDataSet set =
      read_measured_data(std::string(BALLAST_TEST_DATA) + "/../../examples/lab_table2.json");
  REQUIRE(set.conditions.size() == 1);
  CHECK(set.conditions[0].heaps.size() == 10);
  CHECK(set.conditions[0].name == "as declared");
  CHECK(set.conditions[0].config.at("directions") == 4);
  // Table 2's first test in metres (the file is in cm).
  CHECK(set.conditions[0].heaps[0].height_m == Approx(0.326));
  CHECK(set.conditions[0].heaps[0].radii_m[2] == Approx(0.43));
  // The printed L_bar of several tests is not the mean of their L (seed-paper.json's misprint notes).
  CHECK_FALSE(set.warnings.empty());
}

TEST_CASE("tests that declare the same conditions are replicates of one condition", "[measured]") {
  const MeasuredDataSet set = parse_measured_data(three_speeds(), ".");
  REQUIRE(set.conditions.size() == 3);
  for (const MeasuredCondition& c : set.conditions) CHECK(c.heaps.size() == 2);
  CHECK(set.conditions[1].name == "cylinder/lift_speed = 0.04");
  CHECK(set.conditions[2].config.at("floor").at("static_friction") == 0.52);
  CHECK(set.warnings.empty());
  const auto fields = numeric_fields(set.conditions[1].config);
  CHECK(std::find(fields.begin(), fields.end(), std::make_pair(std::string("/cylinder/lift_speed"), 0.04)) !=
        fields.end());

  json single = three_speeds();
  single["tests"].erase(single["tests"].begin());
  const MeasuredDataSet warned = parse_measured_data(single, ".");
  REQUIRE(warned.warnings.size() == 1);
  CHECK_THAT(warned.warnings[0], Catch::Contains("single test"));
}

TEST_CASE("a bad measured data set is refused at the field", "[measured]") {
  json units = three_speeds();
  units["units"] = "inch";
  CHECK_THAT(refusal(units), Catch::StartsWith("/units"));

  json missing = three_speeds();
  missing["tests"][3].erase("H");
  CHECK_THAT(refusal(missing), Catch::Contains("/tests/3") && Catch::Contains("H"));

  json speed = three_speeds();
  speed["tests"][4]["conditions"]["cylinder"]["lift_speed"] = -0.1;
  CHECK_THAT(refusal(speed), Catch::StartsWith("/tests/4/conditions/cylinder/lift_speed"));

  json declared = three_speeds();
  declared["declared"]["floor"]["static_friction"] = -1.0;
  CHECK_THAT(refusal(declared), Catch::StartsWith("/declared/floor/static_friction"));

  json directions = three_speeds();
  directions["declared"]["directions"] = 8;
  CHECK_THAT(refusal(directions), Catch::StartsWith("/tests/0/L") && Catch::Contains("8 directions"));

  json negative = three_speeds();
  negative["tests"][0]["L"][1] = 0.0;
  CHECK_THAT(refusal(negative), Catch::StartsWith("/tests/0/L/1"));
}

namespace {

json two_rounds() {
  return {{"units", "mm"},
          {"force_units", "kN"},
          {"source", "test rounds"},
          {"declared", {{"push", {{"speed", 0.001}}}}},
          {"tests",
           {{{"kind", "lateral"}, {"test", 1}, {"displacement", {0.0, 1.0, 2.0, 4.0}}, {"force", {0.0, 6.5, 8.0, 9.1}}},
            {{"kind", "lateral"},
             {"conditions", {{"push", {{"control", "force"}, {"load_steps", {2000, 4000}}}}}},
             {"notes", "jacked in steps"},
             {"displacement", {0.5, 1.5}},
             {"force", {2.0, 4.0}}}}}};
}

std::string rounds_refusal(const json& doc) {
  try {
    parse_measured_rounds(doc, ".");
  } catch (const SceneFileError& error) {
    return error.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("lateral rounds are read in metres and newtons with their conditions", "[measured][lateral]") {
  const MeasuredRounds set = parse_measured_rounds(two_rounds(), ".");
  REQUIRE(set.rounds.size() == 2);
  CHECK(set.units == "mm");
  CHECK(set.force_units == "kN");
  CHECK(set.rounds[0].label == 1);
  CHECK(set.rounds[0].displacement_m[2] == Approx(0.002));
  CHECK(set.rounds[0].force_n[2] == Approx(8000.0));
  CHECK(set.rounds[1].label == 2);  // its position, from 1
  CHECK(set.rounds[1].notes == "jacked in steps");
  CHECK(set.rounds[1].config.at("push").at("control") == "force");
  CHECK(set.rounds[1].config.at("push").at("speed") == 0.001);  // declared, merged under its own
}

TEST_CASE("bad lateral rounds are refused at the field", "[measured][lateral]") {
  json no_units = two_rounds();
  no_units.erase("force_units");
  CHECK_THAT(rounds_refusal(no_units), Catch::Contains("/force_units"));
  json falling = two_rounds();
  falling["tests"][0]["displacement"] = {0.0, 1.0, 1.0, 4.0};
  CHECK_THAT(rounds_refusal(falling), Catch::Contains("/tests/0/displacement/2") && Catch::Contains("rising"));
  json short_force = two_rounds();
  short_force["tests"][0]["force"] = {0.0, 6.5};
  CHECK_THAT(rounds_refusal(short_force), Catch::Contains("/tests/0/force") && Catch::Contains("2 forces for 4"));
  json bad_condition = two_rounds();
  bad_condition["tests"][1]["conditions"]["push"]["step_hold"] = -1;
  CHECK_THAT(rounds_refusal(bad_condition), Catch::Contains("/tests/1/conditions/push/step_hold"));
  json heap_field = two_rounds();
  heap_field["tests"][0]["H"] = 30;  // a round has no heap height
  CHECK_THAT(rounds_refusal(heap_field), Catch::Contains("/tests/0"));
  json mixed = two_rounds();
  mixed["tests"].push_back({{"H", 30.0}, {"L", {36.0, 37.0}}});
  CHECK_THAT(rounds_refusal(mixed), Catch::Contains("/tests/2/kind") && Catch::Contains("repose test"));
  // A data set for the loop holds one kind of test: a round among heaps is refused by name, and a heap
  // among rounds.
  json heaps = three_speeds();
  heaps["tests"].push_back(two_rounds()["tests"][0]);
  CHECK_THAT(refusal(heaps), Catch::Contains("/tests/6/kind") &&
                                 Catch::Contains("a lateral test in a data set of repose tests"));
  CHECK_THAT(refusal(mixed), Catch::Contains("/tests/2/kind") &&
                                 Catch::Contains("a repose test in a data set of lateral tests"));
  json no_force_units = two_rounds();
  no_force_units.erase("force_units");
  CHECK_THAT(refusal(no_force_units), Catch::Contains("/force_units"));
}

TEST_CASE("lateral rounds that declare the same conditions are replicates of one condition",
          "[measured][lateral]") {
  json doc = two_rounds();
  doc["tests"].push_back(doc["tests"][0]);  // a second round pushed at 1 mm/s
  doc["tests"][2]["test"] = 3;
  doc["tests"][2]["force"] = {0.0, 6.0, 7.5, 8.8};
  const MeasuredDataSet set = parse_measured_data(doc, ".");
  CHECK(set.kind == "lateral");
  CHECK(set.force_units == "kN");
  REQUIRE(set.conditions.size() == 2);
  const MeasuredCondition& steady = set.conditions[0];
  CHECK(steady.kind == "lateral");
  REQUIRE(steady.rounds.size() == 2);
  CHECK(steady.heaps.empty());
  CHECK(steady.rounds[1].label == 3);
  CHECK(steady.rounds[1].force_n[3] == Approx(8800.0));
  // The push as the lateral config reads it: the declared speed, the schema's readings and plateau.
  CHECK(steady.push.speed == 0.001);
  CHECK(steady.push.distance == Approx(0.01));
  CHECK(steady.push.plateau_fraction == Approx(0.2));
  CHECK(set.conditions[1].push.control == ballast::engine::PushControl::Force);
  CHECK(set.conditions[1].name == "push/control = \"force\", push/load_steps/0 = 2000, push/load_steps/1 = 4000");
  // The jacked round stands alone: its scatter is borrowed, and the set says so.
  REQUIRE(set.warnings.size() == 1);
  CHECK_THAT(set.warnings[0], Catch::Contains("single test"));
}

TEST_CASE("the example rounds file reads as one lateral round", "[measured][lateral]") {
  const MeasuredRounds set =
      read_measured_rounds(std::string(BALLAST_TEST_DATA) + "/../../examples/lateral_rounds_small.json");
  REQUIRE(set.rounds.size() == 1);
  CHECK(set.rounds[0].config.at("push").at("speed") == 0.002);
  CHECK(set.rounds[0].displacement_m.front() == Approx(0.0005));
}

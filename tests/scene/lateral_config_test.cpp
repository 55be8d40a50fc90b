// The lateral config: its defaults (the paper's bed), the stone mass, and refusals that name the field.
#include <catch2/catch.hpp>

#include "scene/json_fields.hpp"
#include "scene/lateral_config.hpp"
#include "scene/lateral_result_writer.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

const std::string kData = BALLAST_TEST_DATA;

std::string refusal(const json& doc) {
  try {
    scene::parse_lateral_config(doc, kData);
  } catch (const scene::SceneFileError& error) {
    return error.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("an empty lateral config is the paper's bed of three Type-III sleepers", "[scene][lateral]") {
  const scene::LateralConfig c = scene::parse_lateral_config(json::object(), kData);
  const engine::LateralTest& t = c.test;
  // Seed paper 6.2: three Type-III sleepers pushed at 1 mm/s; the standard cross-section's 0.6 m spacing,
  // 0.35 m under the sleeper, 0.5 m shoulders 0.15 m high, 1:1.75 slopes; optimum 0.72 / 0.56 / 0.27.
  CHECK(t.bed.sleepers == 3);
  CHECK(t.bed.sleeper_spacing == 0.6);
  CHECK(t.bed.depth_under_sleeper == 0.35);
  CHECK(t.bed.shoulder_width == 0.5);
  CHECK(t.bed.shoulder_height == 0.15);
  CHECK(t.bed.side_slope == 1.75);
  CHECK(t.sleeper.length == 2.6);
  CHECK(t.sleeper.base_width == 0.32);
  CHECK(t.sleeper.height == 0.23);
  CHECK(t.sleeper.mass == 340.0);
  CHECK(t.push.speed == 0.001);
  CHECK(t.push.distance == 0.01);
  REQUIRE(t.interactions.size() == 4);
  CHECK(t.interactions[0].restitution == 0.72);
  CHECK(t.interactions[0].static_friction == 0.56);
  CHECK(t.interactions[0].rolling_friction == 0.27);
  CHECK(t.interactions[1].static_friction == 0.52);  // the subgrade, as the repose test's floor
  CHECK(t.interactions[3].static_friction == 0.0);   // the moulds
  CHECK(t.fill_static_friction == 0.1);
  CHECK(c.target_bulk_density == 1780.0);
  CHECK(c.acceptance_at_2mm == 10000.0);
  CHECK_THAT(c.acceptance_source, Catch::Contains("TB 10754"));
  // The default clumps hold less than their stones (ballast_blocky's 10-sphere fill is about 21% short), so
  // the ballast's density is raised by the stone's volume over the clump's.
  CHECK(c.stone_density == 2600.0);
  CHECK(c.stone_volume_ratio > 1.15);
  CHECK(c.stone_volume_ratio < 1.4);
  CHECK(t.materials[engine::kLateralBallast].density == Approx(2600.0 * c.stone_volume_ratio));
  // The paper's bed is some 10^5 particles.
  const double expected = engine::expected_bed_particles(t);
  CHECK(expected > 3e4);
  CHECK(expected < 3e5);
}

TEST_CASE("stone_mass false keeps the ballast's density", "[scene][lateral]") {
  const scene::LateralConfig c = scene::parse_lateral_config(json{{"stone_mass", false}}, kData);
  CHECK(c.test.materials[engine::kLateralBallast].density == 2600.0);
  CHECK(c.stone_volume_ratio == 1.0);
}

TEST_CASE("bad lateral configs are refused with the field named", "[scene][lateral]") {
  CHECK_THAT(refusal({{"bed", {{"sleeper_spacing", 0.3}}}}), Catch::StartsWith("/bed/sleeper_spacing:"));
  CHECK_THAT(refusal({{"bed", {{"sleepers", 2}}}}), Catch::StartsWith("/bed/sleepers:"));
  CHECK_THAT(refusal({{"bed", {{"sleeper_spacing", -1}}}}), Catch::StartsWith("/bed/sleeper_spacing"));
  CHECK_THAT(refusal({{"sleeper", {{"top_width", 0.4}}}}), Catch::StartsWith("/sleeper/top_width:"));
  CHECK_THAT(refusal({{"push", {{"readings", {0.02}}}}}), Catch::StartsWith("/push/readings:"));
  CHECK_THAT(refusal({{"max_particles", 1000}}), Catch::StartsWith("/max_particles:"));
  CHECK_THAT(refusal({{"sleeper", {{"stl", "no_such.stl"}}}}), Catch::StartsWith("/sleeper/stl:"));
  CHECK_THAT(refusal({{"sleeper", {{"material", "ballast"}}}}), Catch::StartsWith("/sleeper/material:"));
  CHECK_THAT(refusal({{"bed", {{"sleeperz", 3}}}}), Catch::Contains("sleeperz"));
  // A mould holds at most its volume of solid stone: the default stones are 2600 kg/m^3 (porosity 0 there).
  CHECK_THAT(refusal({{"compaction", {{"target_bulk_density", 2600}}}}),
             Catch::StartsWith("/compaction/target_bulk_density:") && Catch::Contains("2600"));
  CHECK_THAT(refusal({{"materials", {{"ballast", {{"density", 1500}}}}}}),
             Catch::StartsWith("/compaction/target_bulk_density:") && Catch::Contains("1500"));
  // Force control takes a ramp or steps, and only force control takes them.
  CHECK_THAT(refusal({{"push", {{"load_rate", 100}}}}), Catch::StartsWith("/push/control:"));
  CHECK_THAT(refusal({{"push", {{"control", "force"}}}}), Catch::StartsWith("/push/load_rate:"));
  CHECK_THAT(refusal({{"push", {{"control", "force"}, {"load_rate", 100}, {"load_steps", {1000}}}}}),
             Catch::StartsWith("/push/load_rate:"));
  const scene::LateralConfig jack = scene::parse_lateral_config(
      json{{"push", {{"control", "force"}, {"load_steps", {2000, 4000}}, {"step_hold", 2}}}}, kData);
  CHECK(jack.test.push.control == engine::PushControl::Force);
  CHECK(jack.test.push.load_steps == std::vector<double>{2000, 4000});
  CHECK(jack.test.push.step_hold == 2.0);
}

TEST_CASE("an STL sleeper is reported by its own extent and volume, not the prism's fields", "[scene][lateral]") {
  // tests/data/sleeper.stl: a closed box 0.25 x 0.2 x 0.1 m, so 0.005 m^3.
  const scene::LateralConfig c =
      scene::parse_lateral_config({{"sleeper", {{"stl", "sleeper.stl"}, {"mass", 12.0}}}}, kData);
  const json sleeper = scene::lateral_result_to_json(engine::LateralResult{}, c, "0")["sleeper"];
  CHECK(sleeper["length"].get<double>() == Approx(0.25));
  CHECK(sleeper["width"].get<double>() == Approx(0.2));
  CHECK(sleeper["height"].get<double>() == Approx(0.1));
  CHECK(sleeper["volume"].get<double>() == Approx(0.005).epsilon(1e-9));
  CHECK(sleeper["triangles"] == 12);
  CHECK(sleeper["mass"] == 12.0);
  CHECK_FALSE(sleeper.contains("base_width"));
}

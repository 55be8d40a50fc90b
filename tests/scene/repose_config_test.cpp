// The repose config: its defaults (the paper's test), how parameters set the three pairs, and refusals.
#include <catch2/catch.hpp>

#include "engine/ballast_shapes.hpp"
#include "scene/repose_config.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

const std::string kData = BALLAST_TEST_DATA;

std::string refusal(const json& doc) {
  try {
    scene::parse_repose_config(doc, kData);
  } catch (const scene::SceneFileError& error) {
    return error.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("an empty repose config is the paper's test at the reduced modulus", "[scene][repose]") {
  const scene::ReposeConfig c = scene::parse_repose_config(json::object(), kData);
  const engine::ReposeTest& t = c.test;
  // Seed paper, section 3.2: 250 x 900 mm PVC cylinder lifted at 10 mm/s, ballast-ground friction 0.52;
  // section 5: optimum e 0.72, mu_s 0.56, mu_r 0.27; E reduced from 5.45e10 to 5.45e8 Pa.
  CHECK(t.cylinder_diameter == 0.25);
  CHECK(t.cylinder_height == 0.9);
  CHECK(t.lift_speed == 0.01);
  REQUIRE(t.materials.size() == 3);
  CHECK(t.materials[engine::kReposeBallast].name == "ballast");
  CHECK(t.materials[engine::kReposeFloor].name == "floor");
  CHECK(t.materials[engine::kReposeCylinder].name == "pvc");
  for (const engine::Material& m : t.materials) CHECK(m.youngs_modulus == 5.45e8);
  CHECK(t.materials[engine::kReposeBallast].density == 2600.0);
  CHECK(t.materials[engine::kReposeBallast].poisson_ratio == 0.24);
  REQUIRE(t.interactions.size() == 3);
  const engine::Interaction &ballast = t.interactions[0], &floor = t.interactions[1], &wall = t.interactions[2];
  CHECK(ballast.restitution == 0.72);
  CHECK(ballast.static_friction == 0.56);
  CHECK(ballast.rolling_friction == 0.27);
  CHECK(ballast.rolling_model == engine::RollingModel::ConstantTorque);
  CHECK(floor.material_b == engine::kReposeFloor);
  CHECK(floor.static_friction == 0.52);
  CHECK(floor.restitution == 0.72);
  CHECK(floor.rolling_friction == 0.27);
  CHECK(wall.material_b == engine::kReposeCylinder);
  CHECK(wall.static_friction == 0.0);
  CHECK(wall.rolling_model == engine::RollingModel::None);
  CHECK(c.shape == "ballast_blocky");
  REQUIRE(t.clump_template == 0);
  CHECK(t.templates[0].spheres.size() == 10);
  CHECK(t.grading.source == engine::special_grade_ballast().source);
  CHECK(t.heap_rule.directions == 4);
  CHECK(t.rayleigh_fraction == 0.2);
  CHECK(t.seed == 1);
  CHECK(t.threads == 2);
}

TEST_CASE("repose parameters, modulus, shape and interactions are read as the schema says", "[scene][repose]") {
  const json doc = json::parse(R"({
    "parameters": {"restitution": 0.5, "static_friction": 0.9, "rolling_friction": 0.1, "rolling_model": "epsd"},
    "floor": {"static_friction": 0.3},
    "youngs_modulus": 5.45e10,
    "materials": {"pvc": {"youngs_modulus": 3e9}, "steel": {"density": 7800, "poisson_ratio": 0.3}},
    "cylinder": {"material": "steel"},
    "interactions": [{"materials": ["ballast", "steel"], "restitution": 0.6, "static_friction": 0.2,
                      "rolling_friction": 0.0, "rolling_model": "none"}],
    "shape": {"builtin": "ballast_wedge", "spheres": 6},
    "directions": 8, "seed": 9, "threads": 1
  })");
  const scene::ReposeConfig c = scene::parse_repose_config(doc, kData);
  const engine::ReposeTest& t = c.test;
  CHECK(t.materials[engine::kReposeBallast].youngs_modulus == 5.45e10);
  CHECK(t.materials[engine::kReposeCylinder].name == "steel");
  CHECK(t.materials[engine::kReposeCylinder].density == 7800.0);
  CHECK(t.materials[engine::kReposeCylinder].youngs_modulus == 5.45e10);
  CHECK(t.interactions[0].static_friction == 0.9);
  CHECK(t.interactions[0].rolling_model == engine::RollingModel::ElasticPlastic);
  CHECK(t.interactions[1].static_friction == 0.3);
  CHECK(t.interactions[1].restitution == 0.5);
  CHECK(t.interactions[2].static_friction == 0.2);  // the interactions entry replaced the frictionless wall
  CHECK(t.interactions[2].restitution == 0.6);
  CHECK(c.shape == "ballast_wedge");
  CHECK(t.templates.at(static_cast<std::size_t>(t.clump_template)).spheres.size() == 6);
  CHECK(t.heap_rule.directions == 8);
  CHECK(t.seed == 9);

  // The rolling conventions go with the parameters to the ballast-floor pair as well.
  const scene::ReposeConfig effective =
      scene::parse_repose_config(json::parse(R"({"parameters": {"rolling_lever": "effective"}})"), kData);
  CHECK(effective.test.interactions[0].rolling_lever == engine::RollingLever::Effective);
  CHECK(effective.test.interactions[1].rolling_lever == engine::RollingLever::Effective);
  CHECK(c.test.interactions[0].rolling_lever == engine::RollingLever::Contact);

  const scene::ReposeConfig spheres = scene::parse_repose_config(json::parse(R"({"shape": "sphere"})"), kData);
  CHECK(spheres.test.clump_template == engine::kLoneSphere);
  CHECK(spheres.shape == "sphere");

  const scene::ReposeConfig own = scene::parse_repose_config(json::parse(R"({
    "templates": {"pair": {"spheres": [{"centre": [0, 0, 0], "radius": 0.01}, {"centre": [0.01, 0, 0], "radius": 0.01}]}},
    "shape": "pair"})"), kData);
  CHECK(own.test.templates.at(static_cast<std::size_t>(own.test.clump_template)).name == "pair");
}

TEST_CASE("the tube's friction and the floor's restitution are config fields", "[scene][repose]") {
  const engine::ReposeTest t = scene::parse_repose_config(json::parse(R"({
    "cylinder": {"static_friction": 0.4}, "floor": {"restitution": 0.3}, "parameters": {"restitution": 0.6}})"), kData)
                                   .test;
  CHECK(t.interactions[2].static_friction == 0.4);  // ballast-cylinder
  CHECK(t.interactions[1].restitution == 0.3);
  CHECK(t.interactions[0].restitution == 0.6);
  CHECK(t.interactions[2].restitution == 0.6);  // the tube keeps the ballast's
  const engine::ReposeTest plain = scene::parse_repose_config(json::object(), kData).test;
  CHECK(plain.interactions[2].static_friction == 0.0);
  CHECK(plain.interactions[1].restitution == plain.interactions[0].restitution);
}

TEST_CASE("a bad repose config is refused at the offending field", "[scene][repose]") {
  CHECK_THAT(refusal(json::parse(R"({"cylinder": {"diamter": 0.25}})")), Catch::Contains("/cylinder") && Catch::Contains("diamter"));
  CHECK_THAT(refusal(json::parse(R"({"cylinder": {"lift_speed": -0.01}})")), Catch::StartsWith("/cylinder/lift_speed"));
  CHECK_THAT(refusal(json::parse(R"({"parameters": {"restitution": 1.5}})")), Catch::StartsWith("/parameters/restitution"));
  CHECK_THAT(refusal(json::parse(R"({"parameters": {"rolling_model": "magic"}})")), Catch::StartsWith("/parameters/rolling_model"));
  CHECK_THAT(refusal(json::parse(R"({"youngs_modulus": 0})")), Catch::StartsWith("/youngs_modulus"));
  CHECK_THAT(refusal(json::parse(R"({"floor": {"material": "granite"}})")),
             Catch::StartsWith("/floor/material") && Catch::Contains("granite"));
  CHECK_THAT(refusal(json::parse(R"({"cylinder": {"material": "floor"}})")), Catch::StartsWith("/cylinder/material"));
  CHECK_THAT(refusal(json::parse(R"({"shape": "ballast_round"})")), Catch::StartsWith("/shape") && Catch::Contains("ballast_blocky"));
  CHECK_THAT(refusal(json::parse(R"({"shape": {"builtin": "ballast_wedge", "stl": "x.stl"}})")), Catch::StartsWith("/shape"));
  CHECK_THAT(refusal(json::parse(R"({"shape": {"stl": "no_such_stone.stl"}})")), Catch::StartsWith("/shape") && Catch::Contains("no_such_stone"));
  CHECK_THAT(refusal(json::parse(R"({"grading": {"sieve_sizes": [0.02, 0.01], "passing_pct": [0, 100]}})")), Catch::StartsWith("/grading"));
  CHECK_THAT(refusal(json::parse(R"({"interactions": [{"materials": ["ballast", "glass"], "restitution": 0.5,
              "static_friction": 0.5, "rolling_friction": 0}]})")), Catch::StartsWith("/interactions/0/materials/1"));
  // Configs that would need 10^8 particles or more, refused by the stated limit (max_particles).
  CHECK_THAT(refusal(json::parse(R"({"cylinder": {"diameter": 20, "height": 50}})")),
             Catch::StartsWith("/cylinder") && Catch::Contains("max_particles"));
  CHECK_THAT(refusal(json::parse(R"({"cylinder": {"diameter": 1e300}})")), Catch::StartsWith("/cylinder"));
  CHECK_THAT(refusal(json::parse(R"({"shape": "sphere", "grading": {"sieve_sizes": [0.0001, 0.0002], "passing_pct": [0, 100]}})")),
             Catch::StartsWith("/cylinder") && Catch::Contains("max_particles"));
  CHECK_THAT(refusal(json::parse(R"({"directions": 0})")), Catch::StartsWith("/directions"));
  CHECK_THAT(refusal(json::parse(R"({"threads": 1.5})")), Catch::StartsWith("/threads"));
  // A cylinder narrower than the largest stone is refused before the run: a 10 mm tube cannot take the
  // default grading's 63 mm stones (it used to fail only once the fill had started).
  CHECK_THAT(refusal(json::parse(R"({"cylinder": {"diameter": 0.01}})")),
             Catch::StartsWith("/cylinder") && Catch::Contains("too narrow"));
  CHECK_THAT(refusal(json::parse(R"({"cylinder": {"diameter": 0.03}, "shape": "sphere"})")),
             Catch::StartsWith("/cylinder") && Catch::Contains("too narrow"));
}

// Clump templates and clump particles in scene files.
#include <catch2/catch.hpp>
#include <fstream>

#include "scene/scene_loader.hpp"
#include "scene_test_support.hpp"

using ballast::scene::parse_scene;
using ballast::scene::SceneFileError;
using nlohmann::json;
namespace engine = ballast::engine;
using ballast::test::refusal;

namespace {

json clump_doc() {
  return json::parse(R"({
    "materials": {"ballast": {"density": 2600, "youngs_modulus": 5.45e8, "poisson_ratio": 0.24}},
    "interactions": [{"materials": ["ballast", "ballast"], "restitution": 0.5, "static_friction": 0.5,
                      "rolling_friction": 0.1}],
    "templates": {"pair": {"spheres": [{"centre": [-0.005, 0, 0], "radius": 0.01},
                                       {"centre": [0.005, 0, 0], "radius": 0.01}]}},
    "particles": [{"material": "ballast", "template": "pair", "position": [0, 0, 0.05],
                   "orientation": [2, 0, 0, 0], "scale": 1.5},
                  {"material": "ballast", "radius": 0.01, "position": [0.1, 0, 0.05]}],
    "domain": {"min": [-1, -1, -1], "max": [1, 1, 1]},
    "time": {"duration": 0.001}
  })");
}


}  // namespace

TEST_CASE("templates and clump particles load", "[scene][clump]") {
  const engine::Scene s = parse_scene(clump_doc(), ".");
  REQUIRE(s.templates.size() == 1);
  CHECK(s.templates[0].name == "pair");
  CHECK(s.templates[0].spheres.size() == 2);
  CHECK(s.templates[0].spheres[1].centre.x() == Approx(0.005));
  REQUIRE(s.particles.size() == 2);
  CHECK(s.particles[0].clump_template == 0);
  CHECK(s.particles[0].scale == 1.5);
  CHECK(s.particles[0].orientation.w() == Approx(1.0));  // normalised from [2, 0, 0, 0]
  CHECK(s.particles[1].clump_template == engine::kLoneSphere);
  CHECK(s.particles[1].radius == 0.01);
}

TEST_CASE("clump particles are refused with the field named", "[scene][clump]") {
  json doc = clump_doc();
  doc["particles"][0]["template"] = "cube";
  CHECK_THAT(refusal(doc), Catch::Matchers::Contains("/particles/0/template") &&
                               Catch::Matchers::Contains("unknown template 'cube'"));
  doc = clump_doc();
  doc["particles"][1]["template"] = "pair";
  CHECK_THAT(refusal(doc), Catch::Matchers::StartsWith("/particles/1:") && Catch::Matchers::Contains("not both"));
  doc = clump_doc();
  doc["particles"][1].erase("radius");
  CHECK_THAT(refusal(doc), Catch::Matchers::StartsWith("/particles/1:"));
  doc = clump_doc();
  doc["particles"][1]["scale"] = 2;
  CHECK_THAT(refusal(doc), Catch::Matchers::Contains("/particles/1/scale"));
  doc = clump_doc();
  doc["particles"][0]["orientation"] = {0, 0, 0, 0};
  CHECK_THAT(refusal(doc), Catch::Matchers::Contains("/particles/0/orientation"));
  doc = clump_doc();
  doc["templates"]["pair"]["spheres"][0]["radius"] = -1;
  CHECK_THAT(refusal(doc), Catch::Matchers::Contains("/templates/pair/spheres/0/radius"));
  doc = clump_doc();
  doc["templates"]["pair"]["spheres"] = json::array();
  CHECK_THAT(refusal(doc), Catch::Matchers::Contains("/templates/pair/spheres"));
}

TEST_CASE("templates may be built-in shapes or stone meshes filled with spheres", "[scene][clump]") {
  json doc = clump_doc();
  doc["templates"]["stone"] = {{"builtin", "ballast_blocky"}, {"fill_spheres", 8}};
  doc["templates"]["block"] = {{"stl", "sleeper.stl"}, {"scale", 0.1}, {"fill_spheres", 5}};
  const engine::Scene s = parse_scene(doc, BALLAST_TEST_DATA);
  REQUIRE(s.templates.size() == 3);
  for (const auto& t : s.templates) {
    if (t.name == "stone") CHECK(t.spheres.size() == 8);
    if (t.name == "block") CHECK(t.spheres.size() <= 5);
  }
  doc["templates"]["both"] = {{"builtin", "sphere"}, {"stl", "sleeper.stl"}};
  CHECK_THAT(refusal(doc, BALLAST_TEST_DATA), Catch::Matchers::Contains("/templates/both") &&
                                                  Catch::Matchers::Contains("exactly one"));
  doc["templates"].erase("both");
  doc["templates"]["lost"] = {{"stl", "missing.stl"}};
  CHECK_THAT(refusal(doc, BALLAST_TEST_DATA), Catch::Matchers::Contains("/templates/lost"));
}

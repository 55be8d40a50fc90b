// The grading and fill blocks of scene files.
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

json fill_doc() {
  std::ifstream in(std::string(BALLAST_TEST_DATA) + "/fill_tube.json");
  return json::parse(in);
}


}  // namespace

TEST_CASE("a fill block and its grading load", "[scene][fill]") {
  const engine::Scene s = parse_scene(fill_doc(), ".");
  REQUIRE(s.fill);
  CHECK(s.particles.empty());
  CHECK(s.fill->clump_template == 0);
  CHECK(s.fill->target_mass == 0.3);
  CHECK(s.fill->seed == 2);
  CHECK(s.fill->region.radius == 0.05);
  CHECK(s.fill->grading.sieve_sizes == std::vector<double>{0.010, 0.013, 0.016});
  CHECK(s.fill->grading.source == "test band");
}

TEST_CASE("without a grading the fill uses the special-grade ballast curve", "[scene][fill]") {
  json doc = fill_doc();
  doc.erase("grading");
  const engine::Scene s = parse_scene(doc, ".");
  CHECK(s.fill->grading.sieve_sizes.back() == Approx(0.063));
}

TEST_CASE("bad fill and grading blocks are refused with the field named", "[scene][fill]") {
  using Catch::Matchers::Contains;
  json doc = fill_doc();
  doc["fill"]["target_height"] = 0.1;
  CHECK_THAT(refusal(doc), Contains("/fill") && Contains("exactly one"));
  doc = fill_doc();
  doc["fill"]["template"] = "cube";
  CHECK_THAT(refusal(doc), Contains("/fill/template"));
  doc = fill_doc();
  doc["grading"]["passing_pct"] = {0, 60, 50};
  CHECK_THAT(refusal(doc), Contains("/grading") && Contains("passing_pct[2]"));
  doc = fill_doc();
  doc["grading"]["sizes"] = {0.01};
  CHECK_THAT(refusal(doc), Contains("/grading") && Contains("either"));
  doc = fill_doc();
  doc["fill"]["region"] = {{"type", "cylinder"}, {"radius", 0.05}};
  CHECK_THAT(refusal(doc), Contains("/fill/region") && Contains("base_centre"));
  doc = fill_doc();
  doc.erase("fill");
  CHECK_THAT(refusal(doc), Contains("/grading"));
}

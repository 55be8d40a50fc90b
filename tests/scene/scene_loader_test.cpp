#include "scene/scene_loader.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <variant>

#include "engine/errors.hpp"
#include "scene/json_fields.hpp"
#include "scene/schemas.hpp"

using ballast::scene::parse_scene;
using ballast::scene::rolling_conventions_json;
using ballast::scene::SceneFileError;
using nlohmann::json;
namespace engine = ballast::engine;

namespace {

const std::string kData = BALLAST_TEST_DATA;

json example_doc() {
  std::ifstream in(kData + "/example_scene.json");
  return json::parse(in);
}

// The issue's example without its mesh wall, so these tests do not depend on the STL reader.
json example_without_mesh() {
  json doc = example_doc();
  doc["walls"].erase(2);
  return doc;
}

void require_refused(const json& doc, const std::string& pointer, const std::string& reason_part) {
  try {
    parse_scene(doc, kData);
    FAIL("the scene was accepted; expected a refusal at " << pointer);
  } catch (const SceneFileError& error) {
    INFO("what(): " << error.what());
    CHECK(error.pointer() == pointer);
    CHECK_THAT(error.reason(), Catch::Contains(reason_part));
    CHECK(std::string(error.what()) == (pointer.empty() ? "(document)" : pointer) + ": " + error.reason());
  }
}

}  // namespace

TEST_CASE("the issue's example scene loads with its values", "[scene]") {
  const engine::Scene scene = parse_scene(example_without_mesh(), kData);
  CHECK(scene.seed == 1);
  CHECK(scene.gravity == engine::Vec3(0, 0, -9.81));
  REQUIRE(scene.materials.size() == 3);
  // Indices follow the JSON object's (sorted) key order.
  CHECK(scene.materials[0].name == "ballast");
  CHECK(scene.materials[1].name == "floor");
  CHECK(scene.materials[2].name == "pvc");
  CHECK(scene.materials[2].density == 1400);
  CHECK(scene.materials[2].youngs_modulus == 3.0e9);
  CHECK(scene.materials[2].poisson_ratio == 0.38);

  REQUIRE(scene.interactions.size() == 1);
  const engine::Interaction& interaction = scene.interactions[0];
  CHECK(interaction.material_a == 0);
  CHECK(interaction.material_b == 0);
  CHECK(interaction.restitution == 0.72);
  CHECK(interaction.static_friction == 0.56);
  CHECK(interaction.rolling_friction == 0.27);
  CHECK(interaction.rolling_model == engine::RollingModel::ConstantTorque);
  CHECK_FALSE(interaction.rolling_stiffness.has_value());
  CHECK(interaction.rolling_damping_ratio == 0.3);

  REQUIRE(scene.particles.size() == 1);
  CHECK(scene.particles[0].material == 0);
  CHECK(scene.particles[0].radius == 0.02);
  CHECK(scene.particles[0].position == engine::Vec3(0, 0, 0.1));
  CHECK(scene.particles[0].velocity == engine::Vec3::Zero());

  REQUIRE(scene.walls.size() == 2);
  const auto& plane = std::get<engine::PlaneShape>(scene.walls[0].shape);
  CHECK(scene.walls[0].material == 1);
  CHECK(plane.normal == engine::Vec3(0, 0, 1));
  CHECK(scene.walls[0].velocity == engine::Vec3::Zero());
  const auto& cylinder = std::get<engine::CylinderShape>(scene.walls[1].shape);
  CHECK(scene.walls[1].material == 2);
  CHECK(cylinder.radius == 0.125);
  CHECK(cylinder.height == 0.9);
  CHECK(cylinder.axis == engine::Vec3(0, 0, 1));
  CHECK(scene.walls[1].velocity == engine::Vec3(0, 0, 0.01));

  CHECK(scene.domain.min == engine::Vec3(-1, -1, -0.01));
  CHECK(scene.domain.max == engine::Vec3(1, 1, 2));
  CHECK(scene.domain.max_lost_fraction == 0.05);
  CHECK(scene.time.duration == 0.01);
  CHECK_FALSE(scene.time.time_step.has_value());
  CHECK(scene.time.rayleigh_fraction == 0.2);
  CHECK(scene.time.output_interval == 0.001);
  CHECK(scene.threads == 2);
}

TEST_CASE("the example's mesh wall is read relative to the scene file", "[scene]") {
  const engine::Scene scene = ballast::scene::load_scene_file(kData + "/example_scene.json");
  REQUIRE(scene.walls.size() == 3);
  const auto& mesh = std::get<engine::MeshShape>(scene.walls[2].shape);
  CHECK(mesh.mesh.triangles.size() == 12);
  CHECK(mesh.mesh.vertices.size() == 8);  // welded box corners
  CHECK(mesh.source == kData + "/sleeper.stl");
  CHECK(scene.walls[2].velocity == engine::Vec3(0.001, 0, 0));
}

TEST_CASE("mesh scale multiplies the STL coordinates", "[scene]") {
  json doc = example_doc();
  doc["walls"][2]["scale"] = 2.0;
  const engine::Scene scene = parse_scene(doc, kData);
  const auto& mesh = std::get<engine::MeshShape>(scene.walls[2].shape).mesh;
  double top = 0.0;
  for (const engine::Vec3& v : mesh.vertices) top = std::max(top, v.z());
  CHECK(top == Approx(0.8));
}

TEST_CASE("optional fields take the engine's defaults", "[scene]") {
  json doc = example_without_mesh();
  for (const char* key : {"seed", "gravity", "walls", "threads"}) doc.erase(key);
  doc["domain"].erase("max_lost_fraction");
  doc["time"] = {{"duration", 0.5}};
  doc["particles"][0] = {{"material", "ballast"}, {"radius", 0.01}, {"position", {0, 0, 0}}};
  doc["interactions"][0].erase("rolling_model");
  const engine::Scene scene = parse_scene(doc, kData);
  const engine::Scene defaults;
  CHECK(scene.seed == defaults.seed);
  CHECK(scene.gravity == engine::Vec3(0, 0, -9.81));
  CHECK(scene.walls.empty());
  CHECK(scene.threads == 1);
  CHECK(scene.domain.max_lost_fraction == 0.05);
  CHECK_FALSE(scene.time.time_step.has_value());
  CHECK(scene.time.rayleigh_fraction == 0.2);
  CHECK(scene.time.output_interval == 0.001);
  CHECK(scene.neighbor.skin_fraction == 0.5);
  CHECK(scene.guards.max_overlap_fraction == 0.3);
  CHECK(scene.interactions[0].rolling_model == engine::RollingModel::ConstantTorque);
  CHECK(scene.particles[0].angular_velocity == engine::Vec3::Zero());
}

TEST_CASE("the optional extras map onto the scene", "[scene]") {
  json doc = example_without_mesh();
  doc["interactions"][0]["rolling_model"] = "epsd";
  doc["interactions"][0]["rolling_stiffness"] = 0.02;
  doc["interactions"][0]["rolling_damping_ratio"] = 0.1;
  doc["walls"][1]["torque_point"] = {0, 0, 0.45};
  doc["walls"][1]["axis"] = {0, 0, 2};
  doc["walls"][0]["normal"] = {0, 3, 4};
  doc["neighbor"] = {{"skin_fraction", 0.25}};
  doc["guards"] = {{"max_overlap_fraction", 0.1}};
  doc["time"]["time_step"] = 1e-6;
  doc["seed"] = 42;
  const engine::Scene scene = parse_scene(doc, kData);
  CHECK(scene.interactions[0].rolling_model == engine::RollingModel::ElasticPlastic);
  CHECK(scene.interactions[0].rolling_stiffness == 0.02);
  CHECK(scene.interactions[0].rolling_damping_ratio == 0.1);
  CHECK(scene.walls[1].torque_point == engine::Vec3(0, 0, 0.45));
  CHECK(std::get<engine::CylinderShape>(scene.walls[1].shape).axis == engine::Vec3(0, 0, 1));
  CHECK(std::get<engine::PlaneShape>(scene.walls[0].shape).normal.isApprox(engine::Vec3(0, 0.6, 0.8)));
  CHECK(scene.neighbor.skin_fraction == 0.25);
  CHECK(scene.guards.max_overlap_fraction == 0.1);
  CHECK(scene.time.time_step == 1e-6);
  CHECK(scene.seed == 42);
}

TEST_CASE("the rolling conventions are read, and a factor only for epsd3", "[scene][rolling]") {
  json doc = example_without_mesh();
  json& in = doc["interactions"][0];
  const engine::Scene defaults = parse_scene(doc, kData);
  CHECK(defaults.interactions[0].rolling_lever == engine::RollingLever::Contact);
  CHECK(defaults.interactions[0].rolling_torque_cap);
  in["rolling_model"] = "epsd3";
  in["rolling_lever"] = "effective";
  in["rolling_stiffness_basis"] = "secant";
  in["rolling_stiffness_factor"] = 3.0;
  in["rolling_limit_force"] = "absolute";
  in["rolling_torque_cap"] = false;
  const engine::Interaction read = parse_scene(doc, kData).interactions[0];
  CHECK(read.rolling_model == engine::RollingModel::ElasticPlasticScaled);
  CHECK(read.rolling_lever == engine::RollingLever::Effective);
  CHECK(read.rolling_stiffness_basis == engine::RollingStiffnessBasis::Secant);
  CHECK(read.rolling_stiffness_factor == 3.0);
  CHECK(read.rolling_limit_force == engine::RollingLimitForce::Absolute);
  CHECK_FALSE(read.rolling_torque_cap);
  const json written = rolling_conventions_json(read);
  CHECK(written.at("rolling_lever") == "effective");
  CHECK(written.at("rolling_stiffness_factor") == 3.0);
  in["rolling_model"] = "epsd";
  require_refused(doc, "/interactions/0/rolling_stiffness_factor", "epsd3");
  in["rolling_lever"] = "centre";
  in.erase("rolling_stiffness_factor");
  require_refused(doc, "/interactions/0/rolling_lever", "enum");
}

TEST_CASE("schema errors name the most specific bad field", "[scene]") {
  json doc = example_without_mesh();
  SECTION("a misspelt field") {
    doc["particles"][0].erase("radius");
    doc["particles"][0]["raduis"] = 0.02;
    require_refused(doc, "/particles/0", "raduis");
  }
  SECTION("a misspelt field beside a valid one") {
    doc["particles"][0]["raduis"] = 0.02;
    require_refused(doc, "/particles/0", "raduis");
  }
  SECTION("a misspelt top-level field") {
    doc["gravitiy"] = {0, 0, -9.81};
    require_refused(doc, "", "gravitiy");
  }
  SECTION("a misspelt wall field") {
    doc["walls"][0].erase("normal");
    doc["walls"][0]["nromal"] = {0, 0, 1};
    require_refused(doc, "/walls/0", "nromal");
  }
  SECTION("a field of another wall type") {
    doc["walls"][0]["radius"] = 0.1;
    require_refused(doc, "/walls/0", "radius");
  }
  SECTION("a negative radius") {
    doc["particles"][0]["radius"] = -0.02;
    require_refused(doc, "/particles/0/radius", "greater than");
  }
  SECTION("a zero radius") {
    doc["particles"][0]["radius"] = 0;
    require_refused(doc, "/particles/0/radius", "greater than");
  }
  SECTION("a restitution above 1") {
    doc["interactions"][0]["restitution"] = 1.5;
    require_refused(doc, "/interactions/0/restitution", "less than");
  }
  SECTION("a bad material property") {
    doc["materials"]["pvc"]["poisson_ratio"] = 0.5;
    require_refused(doc, "/materials/pvc/poisson_ratio", "less than");
  }
  SECTION("a vector with two numbers") {
    doc["gravity"] = {0, -9.81};
    require_refused(doc, "/gravity", "no fewer than 3");
  }
  SECTION("a string where a number belongs") {
    doc["walls"][1]["height"] = "0.9";
    require_refused(doc, "/walls/1/height", "type");
  }
  SECTION("an unknown wall type") {
    doc["walls"][0]["type"] = "sphere";
    require_refused(doc, "/walls/0/type", "enum");
  }
  SECTION("an unknown rolling model") {
    doc["interactions"][0]["rolling_model"] = "magic";
    require_refused(doc, "/interactions/0/rolling_model", "enum");
  }
  SECTION("a time step that is neither \"auto\" nor positive") {
    doc["time"]["time_step"] = "fast";
    require_refused(doc, "/time/time_step", "const");
    doc["time"]["time_step"] = -1e-6;
    require_refused(doc, "/time/time_step", "greater than");
  }
  SECTION("a fractional thread count") {
    doc["threads"] = 1.5;
    require_refused(doc, "/threads", "type");
  }
  SECTION("a missing required section") {
    doc.erase("time");
    require_refused(doc, "", "'time'");
  }
  SECTION("a document that is not an object") { require_refused(json::array({1, 2}), "", "type"); }
}

TEST_CASE("semantic errors point at the offending value", "[scene]") {
  json doc = example_without_mesh();
  SECTION("an interaction naming an unknown material") {
    doc["interactions"][0]["materials"][1] = "granite";
    require_refused(doc, "/interactions/0/materials/1", "unknown material 'granite'");
  }
  SECTION("a particle naming an unknown material") {
    doc["particles"][0]["material"] = "granite";
    require_refused(doc, "/particles/0/material", "granite");
  }
  SECTION("a wall naming an unknown material") {
    doc["walls"][1]["material"] = "steel";
    require_refused(doc, "/walls/1/material", "steel");
  }
  SECTION("a duplicate interaction, in either order") {
    doc["interactions"].push_back({{"materials", {"floor", "ballast"}},
                                   {"restitution", 0.5},
                                   {"static_friction", 0.5},
                                   {"rolling_friction", 0.1}});
    doc["interactions"].push_back({{"materials", {"ballast", "floor"}},
                                   {"restitution", 0.6},
                                   {"static_friction", 0.5},
                                   {"rolling_friction", 0.1}});
    require_refused(doc, "/interactions/2", "duplicate interaction");
  }
  SECTION("a zero normal") {
    doc["walls"][0]["normal"] = {0, 0, 0};
    require_refused(doc, "/walls/0/normal", "non-zero");
  }
  SECTION("a zero axis") {
    doc["walls"][1]["axis"] = {0.0, 0.0, 0.0};
    require_refused(doc, "/walls/1/axis", "non-zero");
  }
  SECTION("an empty domain box") {
    doc["domain"]["max"] = {1, -1, 2};
    require_refused(doc, "/domain/max", "/domain/min");
  }
  SECTION("a non-finite number built in code") {
    doc["particles"][0]["radius"] = std::numeric_limits<double>::infinity();
    require_refused(doc, "/particles/0/radius", "finite");
  }
}

TEST_CASE("an unreadable STL is refused at its wall", "[scene]") {
  json doc = example_doc();
  doc["walls"][2]["stl"] = "no_such_sleeper.stl";
  require_refused(doc, "/walls/2/stl", "no_such_sleeper.stl");
}

TEST_CASE("text that is not a scene file is refused", "[scene]") {
  try {
    ballast::scene::parse_scene_text("{\"materials\": ", kData);
    FAIL("accepted");
  } catch (const SceneFileError& error) {
    CHECK(error.pointer().empty());
    CHECK_THAT(error.reason(), Catch::Contains("not valid JSON"));
  }
  CHECK_THROWS_AS(ballast::scene::load_scene_file(kData + "/no_such_scene.json"), SceneFileError);
  CHECK_THROWS_WITH(ballast::scene::load_scene_file(kData), Catch::Contains("folder"));
}

TEST_CASE("read_scene_file keeps the exact bytes it parsed", "[scene]") {
  const ballast::scene::SceneFile file = ballast::scene::read_scene_file(kData + "/drop.json");
  std::ifstream in(kData + "/drop.json", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(file.bytes == bytes);
  CHECK(file.scene.particles.size() == 1);
}

TEST_CASE("JSON pointers escape '~' and '/' in material names", "[scene]") {
  json doc = example_without_mesh();
  doc["materials"]["a/b~c"] = {{"density", -1}, {"youngs_modulus", 1e9}, {"poisson_ratio", 0.3}};
  require_refused(doc, "/materials/a~1b~0c/density", "greater than");
}

TEST_CASE("the schema's rolling models are the engine's", "[scene]") {
  const json schema = json::parse(ballast::scene::scene_schema_text());
  CHECK(schema["$schema"] == "http://json-schema.org/draft-07/schema#");
  std::vector<std::string> engine_names;
  for (const auto& entry : engine::kRollingModels) engine_names.emplace_back(entry.name);
  CHECK(schema["definitions"]["interaction"]["properties"]["rolling_model"]["enum"] == json(engine_names));
}

TEST_CASE("a document nested absurdly deep is refused, not a stack overflow", "[scene]") {
  // An open schema ({}) lets any value through, as the open parts of a request do; the finite-number scan
  // after validation must still stop at a stated depth. 100,000 levels overflowed the stack before.
  const ballast::scene::SchemaValidator open_schema("{}", {});
  const int levels = 100000;
  const json deep = json::parse(std::string(levels, '[') + std::string(levels, ']'));
  try {
    open_schema.validate(deep);
    FAIL("accepted");
  } catch (const SceneFileError& error) {
    CHECK_THAT(error.reason(), Catch::Contains("nested more than 64 levels"));
  }
  // 64 levels are fine.
  CHECK_NOTHROW(open_schema.validate(json::parse(std::string(64, '[') + std::string(64, ']'))));
}

TEST_CASE("a fixed particle and a rigid-body wall load from the scene file, and their misuse is refused",
          "[scene][rigid-wall]") {
  json doc = example_without_mesh();
  doc["particles"][0]["fixed"] = true;
  doc["particles"][0].erase("velocity");
  doc["particles"][0].erase("angular_velocity");
  doc["walls"][0]["body"] = {{"mass", 340.0}, {"free", {"z", "x"}}, {"load", {1000.0, 0.0, 0.0}}};
  const engine::Scene scene = parse_scene(doc, kData);
  CHECK(scene.particles[0].fixed);
  CHECK_FALSE(scene.particles[1].fixed);
  REQUIRE(scene.walls[0].body.has_value());
  CHECK(scene.walls[0].body->mass == 340.0);
  CHECK(scene.walls[0].body->free_axes == std::array<bool, 3>{true, false, true});
  CHECK(scene.walls[0].body->load == engine::Vec3(1000.0, 0.0, 0.0));
  CHECK_FALSE(scene.walls[1].body.has_value());

  json moving = doc;
  moving["particles"][0]["velocity"] = {0.0, 0.0, -1.0};
  require_refused(moving, "/particles/0/velocity", "a fixed particle does not move");
  json bad_axis = doc;
  bad_axis["walls"][0]["body"]["free"] = {"w"};
  require_refused(bad_axis, "/walls/0/body/free/0", "");
  json massless = doc;
  massless["walls"][0]["body"]["mass"] = 0;
  require_refused(massless, "/walls/0/body/mass", "");
  json turning_plane = doc;  // walls/0 is a plane
  turning_plane["walls"][0]["body"]["free_rotation"] = true;
  require_refused(turning_plane, "/walls/0/body/free_rotation", "only a mesh wall can turn");
}

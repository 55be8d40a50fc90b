#include "scene/lateral_config.hpp"

#include <filesystem>
#include <map>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/triangle_mesh.hpp"
#include "scene/json_fields.hpp"
#include "scene/particle_shape.hpp"
#include "scene/schemas.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

constexpr double kDefaultYoungsModulus = 5.45e8;  // Pa: the repose test's, the paper's 5.45e10 reduced a hundredfold

const SchemaValidator& lateral_validator() {
  static const SchemaValidator validator(lateral_schema_text(), {{"scene.schema.json", scene_schema_text()},
                                                                 {"repose.schema.json", repose_schema_text()}});
  return validator;
}

/// Ballast, subgrade, sleeper and mould, from the defaults and the overrides.
std::vector<engine::Material> read_materials(const json& doc, double youngs_modulus) {
  std::map<std::string, engine::Material> known = {
      {"ballast", {"ballast", 2600.0, youngs_modulus, 0.24}},
      {"subgrade", {"subgrade", 2600.0, youngs_modulus, 0.24}},
      {"concrete", {"concrete", 2400.0, youngs_modulus, 0.2}},
      {"mould", {"mould", 2600.0, youngs_modulus, 0.24}},
  };
  read_material_overrides(object_or_empty(doc, "materials"), youngs_modulus, known);
  const std::string subgrade = object_or_empty(doc, "subgrade").value("material", std::string("subgrade"));
  const std::string sleeper = object_or_empty(doc, "sleeper").value("material", std::string("concrete"));
  for (const auto& [name, pointer] : {std::pair{subgrade, "/subgrade/material"}, std::pair{sleeper, "/sleeper/material"}}) {
    if (!known.count(name)) throw SceneFileError(pointer, "unknown material '" + name + "' (add it to 'materials')");
    if (name == "ballast" || name == "mould") throw SceneFileError(pointer, "must not be the " + name + "'s own material");
  }
  if (subgrade == sleeper) throw SceneFileError("/sleeper/material", "must differ from the subgrade's, so their pairs can differ");
  return {known.at("ballast"), known.at(subgrade), known.at(sleeper), known.at("mould")};
}

/// Ballast-ballast from 'parameters'; the subgrade with its friction; the sleeper with its friction and no
/// rolling resistance (a flat concrete face); the moulds frictionless; then 'interactions' over them.
std::vector<engine::Interaction> read_pairs(const json& doc, const std::vector<engine::Material>& materials) {
  const engine::Interaction ballast = read_ballast_parameters(doc, engine::kLateralBallast);
  engine::Interaction subgrade = ballast;
  subgrade.material_b = engine::kLateralSubgrade;
  subgrade.static_friction = object_or_empty(doc, "subgrade").value("static_friction", 0.52);
  engine::Interaction sleeper = ballast;
  sleeper.material_b = engine::kLateralSleeper;
  sleeper.static_friction = object_or_empty(doc, "sleeper").value("static_friction", ballast.static_friction);
  sleeper.rolling_friction = 0.0;
  sleeper.rolling_model = engine::RollingModel::None;
  engine::Interaction mould = sleeper;
  mould.material_b = engine::kLateralMould;
  mould.static_friction = 0.0;
  std::vector<engine::Interaction> pairs = {ballast, subgrade, sleeper, mould};
  if (const auto it = doc.find("interactions"); it != doc.end()) apply_interaction_overrides(*it, materials, pairs);
  return pairs;
}

void read_sleeper(const json& doc, const std::string& base_dir, LateralConfig& config) {
  const json& s = object_or_empty(doc, "sleeper");
  engine::SleeperSpec& sleeper = config.test.sleeper;
  read_optional(s, "length", sleeper.length);
  read_optional(s, "base_width", sleeper.base_width);
  read_optional(s, "top_width", sleeper.top_width);
  read_optional(s, "height", sleeper.height);
  read_optional(s, "mass", sleeper.mass);
  config.sleeper = "prism";
  if (!s.contains("stl")) {
    if (s.contains("scale")) throw SceneFileError("/sleeper/scale", "applies to 'stl' only");
    if (sleeper.top_width > sleeper.base_width)
      throw SceneFileError("/sleeper/top_width", "must not exceed base_width (the sleeper widens downward)");
    return;
  }
  for (const char* key : {"length", "base_width", "top_width", "height"}) {
    if (s.contains(key)) throw SceneFileError(std::string("/sleeper/") + key, "the STL gives the sleeper's shape");
  }
  config.sleeper = s.at("stl").get<std::string>();
  std::filesystem::path path = config.sleeper;
  if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
  try {
    sleeper.mesh = engine::read_stl(path.string(), s.value("scale", 1.0));
  } catch (const engine::SceneError& error) {
    throw SceneFileError("/sleeper/stl", error.what());
  }
}

void read_bed_and_push(const json& doc, engine::LateralTest& t) {
  const json& bed = object_or_empty(doc, "bed");
  t.bed.sleepers = bed.value("sleepers", t.bed.sleepers);
  if (bed.value("ends", "mirror") == "periodic") t.bed.ends = engine::CellEnds::Periodic;
  read_optional(bed, "sleeper_spacing", t.bed.sleeper_spacing);
  read_optional(bed, "depth_under_sleeper", t.bed.depth_under_sleeper);
  read_optional(bed, "shoulder_width", t.bed.shoulder_width);
  read_optional(bed, "shoulder_height", t.bed.shoulder_height);
  read_optional(bed, "side_slope", t.bed.side_slope);
  const json& push = object_or_empty(doc, "push");
  read_optional(push, "speed", t.push.speed);
  read_optional(push, "distance", t.push.distance);
  read_optional(push, "sample_interval", t.push.sample_interval);
  if (push.contains("readings")) t.push.readings = push.at("readings").get<std::vector<double>>();
  read_optional(push, "reading_window", t.push.reading_window);
  read_optional(push, "plateau_fraction", t.push.plateau_fraction);
  if (push.value("control", std::string("displacement")) == "force") t.push.control = engine::PushControl::Force;
  read_optional(push, "load_rate", t.push.load_rate);
  if (push.contains("load_steps")) t.push.load_steps = push.at("load_steps").get<std::vector<double>>();
  read_optional(push, "step_hold", t.push.step_hold);
  const bool force_fields = push.contains("load_rate") || push.contains("load_steps") || push.contains("step_hold");
  if (force_fields && t.push.control != engine::PushControl::Force)
    throw SceneFileError("/push/control", "load_rate, load_steps and step_hold need \"control\": \"force\"");
}

/// The engine names the field it refuses ("bed/sleeper_spacing: ..."); point at it in the document.
[[noreturn]] void rethrow_at_field(const engine::SceneError& error) {
  const std::string what = error.what();
  const std::size_t colon = what.find(": ");
  const std::string field = colon == std::string::npos ? std::string() : what.substr(0, colon);
  const bool is_field = !field.empty() && field.find(' ') == std::string::npos;
  if (is_field) throw SceneFileError("/" + field, what.substr(colon + 2));
  throw SceneFileError("", what);
}

}  // namespace

LateralConfig parse_lateral_config(const json& doc, const std::string& base_dir) {
  lateral_validator().validate(doc);
  LateralConfig config;
  engine::LateralTest& t = config.test;
  t.materials = read_materials(doc, doc.value("youngs_modulus", kDefaultYoungsModulus));
  t.interactions = read_pairs(doc, t.materials);
  read_sleeper(doc, base_dir, config);
  read_bed_and_push(doc, t);
  ParticleShape shape = read_particle_shape(doc, base_dir);
  t.templates = std::move(shape.templates);
  t.clump_template = shape.clump_template;
  config.shape = shape.name;
  config.stone_density = t.materials[engine::kLateralBallast].density;
  if (doc.value("stone_mass", true)) {
    config.stone_volume_ratio = shape.stone_volume_ratio;
    t.materials[engine::kLateralBallast].density *= shape.stone_volume_ratio;
  }
  if (const auto it = doc.find("grading"); it != doc.end()) t.grading = read_grading(*it);
  const json& compaction = object_or_empty(doc, "compaction");
  t.fill_static_friction = compaction.value("fill_static_friction", 0.1);
  read_optional(compaction, "target_bulk_density", config.target_bulk_density);
  // A bed's bulk density is its stones' density times their packing fraction, which is below 1: a mould cannot
  // hold more ballast than its volume of solid stone.
  if (!(config.target_bulk_density < config.stone_density)) {
    std::ostringstream m;
    m << config.target_bulk_density << " kg/m^3 is not below the stones' own density ("
      << config.stone_density << " kg/m^3, materials' ballast): no bed of them is that dense, its porosity "
      << "would be " << 1.0 - config.target_bulk_density / config.stone_density;
    throw SceneFileError("/compaction/target_bulk_density", m.str());
  }
  const json& acceptance = object_or_empty(doc, "acceptance");
  read_optional(acceptance, "resistance_at_2mm", config.acceptance_at_2mm);
  config.acceptance_source =
      acceptance.value("source", std::string("TB 10754 (Chinese high-speed lines), as quoted; not checked here"));
  read_optional(doc, "rayleigh_fraction", t.rayleigh_fraction);
  read_optional(doc, "fill_settle_kinetic_energy", t.fill_settle_kinetic_energy);
  read_optional(doc, "static_kinetic_energy", t.static_kinetic_energy);
  read_optional(doc, "max_fill_time", t.max_fill_time);
  read_optional(doc, "max_settle_time", t.max_settle_time);
  read_optional(doc, "lowering_speed", t.lowering_speed);
  read_optional(doc, "max_particles", t.max_particles);
  t.seed = doc.value("seed", t.seed);
  t.threads = doc.value("threads", t.threads);
  try {
    (void)engine::lateral_scene(t);  // what only the whole bed can check: a crib narrower than a stone, say
  } catch (const engine::SceneError& error) {
    rethrow_at_field(error);
  }
  return config;
}

LateralConfigFile read_lateral_config(const std::string& path) {
  LateralConfigFile file;
  file.bytes = read_bytes(path);
  file.config = parse_lateral_config(parse_json_bytes(file.bytes), std::filesystem::path(path).parent_path().string());
  return file;
}

}  // namespace ballast::scene

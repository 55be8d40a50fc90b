#include "scene/repose_config.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "engine/errors.hpp"
#include "scene/particle_shape.hpp"
#include "scene/schemas.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

constexpr double kDefaultYoungsModulus = 5.45e8;  // Pa: the paper's 5.45e10 reduced a hundredfold

const SchemaValidator& repose_validator() {
  static const SchemaValidator validator(repose_schema_text(), {{"scene.schema.json", scene_schema_text()}});
  return validator;
}

/// The three materials of the test: ballast, floor and cylinder, from the defaults and the overrides.
std::vector<engine::Material> read_materials(const json& doc, double youngs_modulus, std::string& floor_name,
                                             std::string& cylinder_name) {
  std::map<std::string, engine::Material> known = {
      {"ballast", {"ballast", 2600.0, youngs_modulus, 0.24}},
      {"floor", {"floor", 2600.0, youngs_modulus, 0.24}},
      {"pvc", {"pvc", 1400.0, youngs_modulus, 0.38}},
  };
  read_material_overrides(object_or_empty(doc, "materials"), youngs_modulus, known);
  floor_name = object_or_empty(doc, "floor").value("material", std::string("floor"));
  cylinder_name = object_or_empty(doc, "cylinder").value("material", std::string("pvc"));
  for (const auto& [name, pointer] : {std::pair{floor_name, "/floor/material"}, std::pair{cylinder_name, "/cylinder/material"}}) {
    if (!known.count(name)) throw SceneFileError(pointer, "unknown material '" + name + "' (add it to 'materials')");
    if (name == "ballast") throw SceneFileError(pointer, "must not be the ballast's own material");
  }
  if (floor_name == cylinder_name) {
    throw SceneFileError("/cylinder/material", "must differ from the floor's material, so their pairs can differ");
  }
  return {known.at("ballast"), known.at(floor_name), known.at(cylinder_name)};
}

/// Ballast-ballast from 'parameters', ballast-floor with the floor's friction (and restitution), the cylinder
/// with its own friction (none by default); then each entry of 'interactions' replaces the pair it names.
std::vector<engine::Interaction> read_pairs(const json& doc, const std::vector<engine::Material>& materials) {
  const engine::Interaction ballast = read_ballast_parameters(doc, engine::kReposeBallast);
  engine::Interaction floor = ballast;
  floor.material_b = engine::kReposeFloor;
  floor.static_friction = object_or_empty(doc, "floor").value("static_friction", 0.52);
  floor.restitution = object_or_empty(doc, "floor").value("restitution", ballast.restitution);
  engine::Interaction cylinder;
  cylinder.material_a = engine::kReposeBallast;
  cylinder.material_b = engine::kReposeCylinder;
  cylinder.restitution = ballast.restitution;
  cylinder.static_friction = object_or_empty(doc, "cylinder").value("static_friction", 0.0);
  cylinder.rolling_friction = 0.0;
  cylinder.rolling_model = engine::RollingModel::None;
  cylinder.tangential_spring = ballast.tangential_spring;
  std::vector<engine::Interaction> pairs = {ballast, floor, cylinder};
  if (const auto it = doc.find("interactions"); it != doc.end()) apply_interaction_overrides(*it, materials, pairs);
  return pairs;
}

}  // namespace

ReposeConfig parse_repose_config(const json& doc, const std::string& base_dir) {
  repose_validator().validate(doc);
  ReposeConfig config;
  engine::ReposeTest& t = config.test;
  const json& cylinder = object_or_empty(doc, "cylinder");
  read_optional(cylinder, "diameter", t.cylinder_diameter);
  read_optional(cylinder, "height", t.cylinder_height);
  read_optional(cylinder, "lift_speed", t.lift_speed);
  std::string floor_name, cylinder_name;
  t.materials = read_materials(doc, doc.value("youngs_modulus", kDefaultYoungsModulus), floor_name, cylinder_name);
  t.interactions = read_pairs(doc, t.materials);
  ParticleShape shape = read_particle_shape(doc, base_dir);
  t.templates = std::move(shape.templates);
  t.clump_template = shape.clump_template;
  config.shape = shape.name;
  if (const auto it = doc.find("grading"); it != doc.end()) t.grading = read_grading(*it);
  const json& rule = object_or_empty(doc, "heap_rule");
  read_optional(rule, "gap_diameters", t.heap_rule.gap_diameters);
  read_optional(rule, "strip_half_width_diameters", t.heap_rule.strip_half_width_diameters);
  read_optional(rule, "min_height_diameters", t.heap_rule.min_height_diameters);
  read_optional(rule, "min_heap_fraction", t.heap_rule.min_heap_fraction);
  t.heap_rule.directions = doc.value("directions", t.heap_rule.directions);
  read_optional(doc, "rayleigh_fraction", t.rayleigh_fraction);
  read_optional(doc, "fill_settle_kinetic_energy", t.fill_settle_kinetic_energy);
  read_optional(doc, "static_kinetic_energy", t.static_kinetic_energy);
  read_optional(doc, "max_fill_time", t.max_fill_time);
  read_optional(doc, "max_settle_time", t.max_settle_time);
  read_optional(doc, "max_particles", t.max_particles);
  t.seed = doc.value("seed", t.seed);
  t.threads = doc.value("threads", t.threads);
  // What only the whole test can check (a cylinder narrower than the largest stone, say) comes back as a
  // SceneError from the engine; name the cylinder, the usual cause.
  try {
    (void)engine::repose_scene(t);
  } catch (const engine::SceneError& error) {
    throw SceneFileError("/cylinder", error.what());
  }
  return config;
}

std::vector<NamedFile> repose_config_files(const json& doc) {
  // The same two places read_shape and read_templates open files from.
  std::vector<NamedFile> files;
  if (!doc.is_object()) return files;
  if (const auto shape = doc.find("shape"); shape != doc.end() && shape->is_object()) {
    if (const auto stl = shape->find("stl"); stl != shape->end() && stl->is_string()) {
      files.push_back({"/shape/stl", stl->get<std::string>()});
    }
  }
  if (const auto templates = doc.find("templates"); templates != doc.end() && templates->is_object()) {
    for (const auto& [name, item] : templates->items()) {
      if (!item.is_object()) continue;
      if (const auto stl = item.find("stl"); stl != item.end() && stl->is_string()) {
        files.push_back({child_pointer("/templates", name) + "/stl", stl->get<std::string>()});
      }
    }
  }
  if (const auto sleeper = doc.find("sleeper"); sleeper != doc.end() && sleeper->is_object()) {
    if (const auto stl = sleeper->find("stl"); stl != sleeper->end() && stl->is_string()) {
      files.push_back({"/sleeper/stl", stl->get<std::string>()});
    }
  }
  return files;
}

ReposeConfigFile read_repose_config(const std::string& path) {
  ReposeConfigFile file;
  file.bytes = read_bytes(path);
  file.config = parse_repose_config(parse_json_bytes(file.bytes), std::filesystem::path(path).parent_path().string());
  return file;
}

}  // namespace ballast::scene

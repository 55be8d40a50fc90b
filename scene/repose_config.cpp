#include "scene/repose_config.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "engine/ballast_shapes.hpp"
#include "engine/errors.hpp"
#include "scene/schemas.hpp"

namespace ballast::scene {

using nlohmann::json;

namespace {

/// A stone's fill unless the config says otherwise: 10 spheres, none smaller than 0.7 of the largest that
/// fits. For ballast_blocky that raises the smallest sphere from 0.20 to 0.30 of the sieve size (a 1.5 times
/// larger time step) for the same volume error, -21% (`ballast shapes --spheres 10 --min-radius-ratio 0.7`).
constexpr int kDefaultShapeSpheres = 10;
constexpr double kDefaultMinRadiusRatio = 0.7;
constexpr double kDefaultYoungsModulus = 5.45e8;  // Pa: the paper's 5.45e10 reduced a hundredfold

const SchemaValidator& repose_validator() {
  static const SchemaValidator validator(repose_schema_text(), {{"scene.schema.json", scene_schema_text()}});
  return validator;
}

const json& object_or_empty(const json& doc, const char* key) {
  static const json empty = json::object();
  const auto it = doc.find(key);
  return it == doc.end() ? empty : *it;
}

/// The three materials of the test: ballast, floor and cylinder, from the defaults and the overrides.
std::vector<engine::Material> read_materials(const json& doc, double youngs_modulus, std::string& floor_name,
                                             std::string& cylinder_name) {
  std::map<std::string, engine::Material> known = {
      {"ballast", {"ballast", 2600.0, youngs_modulus, 0.24}},
      {"floor", {"floor", 2600.0, youngs_modulus, 0.24}},
      {"pvc", {"pvc", 1400.0, youngs_modulus, 0.38}},
  };
  for (const auto& [name, item] : object_or_empty(doc, "materials").items()) {
    engine::Material& m = known.try_emplace(name, engine::Material{name, 2600.0, youngs_modulus, 0.24}).first->second;
    read_optional(item, "density", m.density);
    read_optional(item, "youngs_modulus", m.youngs_modulus);
    read_optional(item, "poisson_ratio", m.poisson_ratio);
  }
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
  const json& p = object_or_empty(doc, "parameters");
  engine::Interaction ballast;
  ballast.material_a = ballast.material_b = engine::kReposeBallast;
  ballast.restitution = p.value("restitution", 0.72);
  ballast.static_friction = p.value("static_friction", 0.56);
  ballast.rolling_friction = p.value("rolling_friction", 0.27);
  read_rolling_conventions(p, "/parameters", ballast);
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
  if (const auto it = doc.find("interactions"); it != doc.end()) {
    for (const engine::Interaction& given : read_interactions(*it, MaterialTable(materials))) {
      const auto same = std::find_if(pairs.begin(), pairs.end(), [&](const engine::Interaction& q) {
        return std::minmax(q.material_a, q.material_b) == std::minmax(given.material_a, given.material_b);
      });
      if (same == pairs.end()) {
        pairs.push_back(given);
      } else {
        *same = given;
      }
    }
  }
  return pairs;
}

/// The particles' shape: lone spheres, a template of 'templates', or a built-in or STL stone filled here.
void read_shape(const json& doc, const std::string& base_dir, ReposeConfig& config) {
  engine::ReposeTest& t = config.test;
  if (const auto it = doc.find("templates"); it != doc.end()) t.templates = read_templates(*it, base_dir);
  const json shape = doc.value("shape", json("ballast_blocky"));
  try {
    if (shape.is_string()) {
      const std::string name = shape.get<std::string>();
      config.shape = name;
      if (name == "sphere") return;
      const auto known = std::find_if(t.templates.begin(), t.templates.end(),
                                      [&](const engine::ClumpTemplate& c) { return c.name == name; });
      if (known != t.templates.end()) {
        t.clump_template = static_cast<std::int32_t>(known - t.templates.begin());
        return;
      }
      engine::ShapeFillSettings settings{kDefaultShapeSpheres};
      settings.min_radius_ratio = kDefaultMinRadiusRatio;
      t.templates.push_back(engine::builtin_shape(name, settings).clump);
    } else {
      const bool builtin = shape.contains("builtin"), stl = shape.contains("stl");
      if (builtin == stl) throw SceneFileError("/shape", "give exactly one of 'builtin' and 'stl'");
      if (builtin && shape.contains("scale")) throw SceneFileError("/shape/scale", "applies to 'stl' only");
      engine::ShapeFillSettings settings{shape.value("spheres", kDefaultShapeSpheres)};
      settings.min_radius_ratio = shape.value("min_radius_ratio", kDefaultMinRadiusRatio);
      if (builtin) {
        config.shape = shape.at("builtin").get<std::string>();
        t.templates.push_back(engine::builtin_shape(config.shape, settings).clump);
      } else {
        std::filesystem::path path = shape.at("stl").get<std::string>();
        if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
        config.shape = path.stem().string();
        engine::FilledShape filled =
            engine::fill_with_spheres(engine::read_stl(path.string(), shape.value("scale", 1.0)), config.shape, settings);
        t.templates.push_back(std::move(filled.clump));
      }
    }
  } catch (const engine::SceneError& error) {
    throw SceneFileError("/shape", error.what());
  }
  t.templates.back().name = config.shape;
  t.clump_template = static_cast<std::int32_t>(t.templates.size() - 1);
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
  read_shape(doc, base_dir, config);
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
  return files;
}

ReposeConfigFile read_repose_config(const std::string& path) {
  ReposeConfigFile file;
  file.bytes = read_bytes(path);
  json doc;
  try {
    doc = json::parse(file.bytes);
  } catch (const json::exception& error) {
    throw SceneFileError("", std::string("not valid JSON: ") + error.what());
  }
  file.config = parse_repose_config(doc, std::filesystem::path(path).parent_path().string());
  return file;
}

}  // namespace ballast::scene

#include "scene/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <system_error>
#include <utility>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "engine/ballast_shapes.hpp"
#include "engine/errors.hpp"
#include "engine/grading.hpp"
#include "scene/scene_schema.hpp"

namespace ballast::scene {

using nlohmann::json;

SceneFileError::SceneFileError(std::string pointer, std::string reason)
    : std::runtime_error((pointer.empty() ? std::string("(document)") : pointer) + ": " + reason),
      pointer_(std::move(pointer)),
      reason_(std::move(reason)) {}

namespace {

// The embedded schema, compiled once; valijson only reads it while validating.
const valijson::Schema& compiled_schema() {
  static const std::unique_ptr<const valijson::Schema> schema = [] {
    const json doc = json::parse(scene_schema_text());
    auto compiled = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(doc), *compiled);
    return compiled;
  }();
  return *schema;
}

/// Appends one reference token to a JSON pointer, escaped as RFC 6901 says.
std::string child_pointer(const std::string& pointer, const std::string& token) {
  std::string out = pointer + '/';
  for (char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string child_pointer(const std::string& pointer, std::size_t index) {
  return pointer + '/' + std::to_string(index);
}

/// valijson names a location as {"<root>", "[particles]", "[0]", "[radius]"}; that is "/particles/0/radius".
std::string pointer_from_context(const std::vector<std::string>& context) {
  std::string pointer;
  for (std::size_t i = 0; i < context.size(); ++i) {
    const std::string& part = context[i];
    if (i == 0 && part == "<root>") continue;
    const bool bracketed = part.size() >= 2 && part.front() == '[' && part.back() == ']';
    pointer = child_pointer(pointer, bracketed ? part.substr(1, part.size() - 2) : part);
  }
  return pointer;
}

/// Whether a valijson error is the one `additionalProperties: false` raises for an unknown property.
bool is_unknown_property_error(const valijson::ValidationResults::Error& error) {
  return error.description.rfind("Object contains a property", 0) == 0;
}

// Programmatically built documents can hold inf or NaN (parsed text cannot), which the schema's range checks
// let through. Run after validation, whose closed objects and typed arrays bound the depth of this recursion.
void check_finite(const json& value, const std::string& pointer) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    throw SceneFileError(pointer, "must be a finite number");
  }
  if (value.is_object()) {
    for (const auto& [key, child] : value.items()) check_finite(child, child_pointer(pointer, key));
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) check_finite(value[i], child_pointer(pointer, i));
  }
}

void validate_against_schema(const json& doc) {
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  if (validator.validate(compiled_schema(), valijson::adapters::NlohmannJsonAdapter(doc), &results)) return;

  // valijson queues an error before the errors of the objects and arrays that contain it, so the first one is
  // the most specific. A misspelt property also makes its object miss a required one; the unknown name is the
  // real cause, so it wins over other errors at the same location.
  valijson::ValidationResults::Error first;
  results.popError(first);
  valijson::ValidationResults::Error other;
  while (!is_unknown_property_error(first) && results.popError(other)) {
    if (other.context == first.context && is_unknown_property_error(other)) first = other;
  }
  throw SceneFileError(pointer_from_context(first.context), first.description);
}

engine::Vec3 vec3(const json& value) {
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

// Optional fields overwrite the engine's defaults only when present, so the defaults live in one place.
void read_optional(const json& object, const char* key, double& out) {
  if (const auto it = object.find(key); it != object.end()) out = it->get<double>();
}

void read_optional(const json& object, const char* key, engine::Vec3& out) {
  if (const auto it = object.find(key); it != object.end()) out = vec3(*it);
}

engine::Vec3 unit_vector(const json& value, const std::string& pointer) {
  const engine::Vec3 raw = vec3(value);
  // stableNorm, because squaring components near the double range would overflow to inf.
  const double length = raw.stableNorm();
  if (!(length > 0.0) || !std::isfinite(length)) throw SceneFileError(pointer, "must be a non-zero vector");
  return raw / length;
}

/// Material names to their indices in Scene::materials.
class MaterialTable {
 public:
  explicit MaterialTable(const std::vector<engine::Material>& materials) {
    for (std::size_t i = 0; i < materials.size(); ++i) {
      index_.emplace(materials[i].name, static_cast<std::uint32_t>(i));
      if (!known_.empty()) known_ += ", ";
      known_ += "'" + materials[i].name + "'";
    }
  }

  /// The index of the material `name` (a JSON string); throws SceneFileError at `pointer` if unknown.
  std::uint32_t index_of(const json& name, const std::string& pointer) const {
    const std::string text = name.get<std::string>();
    const auto it = index_.find(text);
    if (it == index_.end()) {
      throw SceneFileError(pointer, "unknown material '" + text + "' (known: " + known_ + ")");
    }
    return it->second;
  }

 private:
  std::map<std::string, std::uint32_t> index_;
  std::string known_;
};

std::vector<engine::Material> read_materials(const json& materials) {
  std::vector<engine::Material> out;
  for (const auto& [name, item] : materials.items()) {
    engine::Material material;
    material.name = name;
    material.density = item.at("density").get<double>();
    material.youngs_modulus = item.at("youngs_modulus").get<double>();
    material.poisson_ratio = item.at("poisson_ratio").get<double>();
    out.push_back(std::move(material));
  }
  return out;
}

std::vector<engine::Interaction> read_interactions(const json& interactions, const MaterialTable& materials) {
  std::vector<engine::Interaction> out;
  // Unordered material pair -> pointer of the interaction that defined it.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::string> defined;
  for (std::size_t i = 0; i < interactions.size(); ++i) {
    const json& item = interactions[i];
    const std::string pointer = child_pointer("/interactions", i);
    engine::Interaction interaction;
    const json& names = item.at("materials");
    interaction.material_a = materials.index_of(names[0], pointer + "/materials/0");
    interaction.material_b = materials.index_of(names[1], pointer + "/materials/1");
    const std::pair<std::uint32_t, std::uint32_t> pair =
        std::minmax(interaction.material_a, interaction.material_b);
    if (const auto [it, inserted] = defined.emplace(pair, pointer); !inserted) {
      throw SceneFileError(pointer, "duplicate interaction for materials '" + names[0].get<std::string>() +
                                        "' and '" + names[1].get<std::string>() + "' (already given at " +
                                        it->second + ")");
    }
    interaction.restitution = item.at("restitution").get<double>();
    interaction.static_friction = item.at("static_friction").get<double>();
    interaction.rolling_friction = item.at("rolling_friction").get<double>();
    if (const auto it = item.find("rolling_model"); it != item.end()) {
      const auto model = engine::rolling_model_from_name(it->get<std::string>());
      // The schema lists the same names as the engine's table; this only trips if the two drift apart.
      if (!model) throw SceneFileError(pointer + "/rolling_model", "unknown rolling model");
      interaction.rolling_model = *model;
    }
    if (const auto it = item.find("rolling_stiffness"); it != item.end()) {
      interaction.rolling_stiffness = it->get<double>();
    }
    read_optional(item, "rolling_damping_ratio", interaction.rolling_damping_ratio);
    out.push_back(interaction);
  }
  return out;
}

/// The templates, in the JSON object's order (their indices in Scene::templates): given as spheres, or
/// as a stone mesh or built-in shape filled with spheres here.
std::vector<engine::ClumpTemplate> read_templates(const json& templates, const std::string& base_dir) {
  std::vector<engine::ClumpTemplate> out;
  for (const auto& [name, item] : templates.items()) {
    const std::string pointer = child_pointer("/templates", name);
    const int forms = int(item.contains("spheres")) + int(item.contains("stl")) + int(item.contains("builtin"));
    if (forms != 1) throw SceneFileError(pointer, "give exactly one of 'spheres', 'stl' and 'builtin'");
    if (item.contains("spheres")) {
      for (const char* mesh_only : {"scale", "fill_spheres"}) {
        if (item.contains(mesh_only)) throw SceneFileError(pointer + "/" + mesh_only, "applies to 'stl' or 'builtin' only");
      }
      engine::ClumpTemplate t{name, {}};
      for (const json& sphere : item.at("spheres")) {
        t.spheres.push_back({vec3(sphere.at("centre")), sphere.at("radius").get<double>()});
      }
      out.push_back(std::move(t));
      continue;
    }
    engine::ShapeFillSettings settings;
    if (const auto it = item.find("fill_spheres"); it != item.end()) settings.spheres = it->get<int>();
    try {
      engine::FilledShape shape;
      if (item.contains("builtin")) {
        if (item.contains("scale")) throw SceneFileError(pointer + "/scale", "applies to 'stl' only");
        shape = engine::builtin_shape(item.at("builtin").get<std::string>(), settings);
      } else {
        std::filesystem::path stl = item.at("stl").get<std::string>();
        if (stl.is_relative()) stl = std::filesystem::path(base_dir) / stl;
        double scale = 1.0;
        read_optional(item, "scale", scale);
        shape = engine::fill_with_spheres(engine::read_stl(stl.string(), scale), name, settings);
      }
      shape.clump.name = name;
      out.push_back(std::move(shape.clump));
    } catch (const engine::SceneError& error) {
      throw SceneFileError(pointer, error.what());
    }
  }
  return out;
}

/// The index of the template a name refers to, or a refusal at `pointer`.
std::int32_t template_index(const json& name_value, const std::vector<engine::ClumpTemplate>& templates,
                            const std::string& pointer) {
  const std::string name = name_value.get<std::string>();
  const auto found = std::find_if(templates.begin(), templates.end(),
                                  [&](const engine::ClumpTemplate& t) { return t.name == name; });
  if (found == templates.end()) throw SceneFileError(pointer, "unknown template '" + name + "'");
  return static_cast<std::int32_t>(found - templates.begin());
}

std::vector<engine::ParticleSpec> read_particles(const json& particles, const MaterialTable& materials,
                                                 const std::vector<engine::ClumpTemplate>& templates) {
  std::vector<engine::ParticleSpec> out;
  out.reserve(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const json& item = particles[i];
    const std::string pointer = child_pointer("/particles", i);
    engine::ParticleSpec particle;
    particle.material = materials.index_of(item.at("material"), pointer + "/material");
    const bool has_radius = item.contains("radius"), has_template = item.contains("template");
    if (has_radius == has_template) {
      throw SceneFileError(pointer, has_radius ? "give either 'radius' (a sphere) or 'template' (a clump), not both"
                                               : "needs 'radius' (a sphere) or 'template' (a clump)");
    }
    if (has_radius) {
      for (const char* clump_only : {"orientation", "scale"}) {
        if (item.contains(clump_only)) {
          throw SceneFileError(pointer + "/" + clump_only, "applies to clumps only; this particle is a sphere");
        }
      }
      particle.radius = item.at("radius").get<double>();
    } else {
      particle.clump_template = template_index(item.at("template"), templates, pointer + "/template");
      read_optional(item, "scale", particle.scale);
      if (const auto it = item.find("orientation"); it != item.end()) {
        const Eigen::Quaterniond q((*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>(),
                                   (*it)[3].get<double>());
        if (!(q.norm() > 0.0)) throw SceneFileError(pointer + "/orientation", "must be a non-zero quaternion");
        particle.orientation = q.normalized();
      }
    }
    particle.position = vec3(item.at("position"));
    read_optional(item, "velocity", particle.velocity);
    read_optional(item, "angular_velocity", particle.angular_velocity);
    out.push_back(particle);
  }
  return out;
}

engine::MeshShape read_mesh(const json& item, const std::string& pointer, const std::string& base_dir) {
  std::filesystem::path stl = item.at("stl").get<std::string>();
  if (stl.is_relative()) stl = std::filesystem::path(base_dir) / stl;
  double scale = 1.0;
  read_optional(item, "scale", scale);
  engine::MeshShape shape;
  shape.source = stl.string();
  try {
    shape.mesh = engine::read_stl(shape.source, scale);
  } catch (const engine::SceneError& error) {
    throw SceneFileError(pointer + "/stl", error.what());
  }
  return shape;
}

std::vector<engine::WallSpec> read_walls(const json& walls, const MaterialTable& materials,
                                         const std::string& base_dir) {
  std::vector<engine::WallSpec> out;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const json& item = walls[i];
    const std::string pointer = child_pointer("/walls", i);
    engine::WallSpec wall;
    wall.material = materials.index_of(item.at("material"), pointer + "/material");
    read_optional(item, "velocity", wall.velocity);
    read_optional(item, "torque_point", wall.torque_point);
    const std::string type = item.at("type").get<std::string>();
    if (type == "plane") {
      engine::PlaneShape plane;
      plane.point = vec3(item.at("point"));
      plane.normal = unit_vector(item.at("normal"), pointer + "/normal");
      wall.shape = plane;
    } else if (type == "cylinder") {
      engine::CylinderShape cylinder;
      cylinder.base = vec3(item.at("base"));
      cylinder.axis = unit_vector(item.at("axis"), pointer + "/axis");
      cylinder.radius = item.at("radius").get<double>();
      cylinder.height = item.at("height").get<double>();
      wall.shape = cylinder;
    } else {  // "mesh", the only type left by the schema's enum
      wall.shape = read_mesh(item, pointer, base_dir);
    }
    out.push_back(std::move(wall));
  }
  return out;
}

std::vector<double> numbers(const json& array) { return array.get<std::vector<double>>(); }

engine::Grading read_grading(const json& item) {
  const bool curve = item.contains("sieve_sizes") || item.contains("passing_pct");
  const bool classes = item.contains("sizes") || item.contains("mass_fractions");
  if (curve == classes) {
    throw SceneFileError("/grading", "give either sieve_sizes with passing_pct, or sizes with mass_fractions");
  }
  const std::string source = item.value("source", std::string("scene file"));
  try {
    if (curve) {
      if (!item.contains("sieve_sizes") || !item.contains("passing_pct"))
        throw SceneFileError("/grading", "a sieve curve needs both sieve_sizes and passing_pct");
      return engine::grading_from_sieve_curve(numbers(item.at("sieve_sizes")), numbers(item.at("passing_pct")), source);
    }
    if (!item.contains("sizes") || !item.contains("mass_fractions"))
      throw SceneFileError("/grading", "size classes need both sizes and mass_fractions");
    return engine::grading_from_size_classes(numbers(item.at("sizes")), numbers(item.at("mass_fractions")), source);
  } catch (const engine::SceneError& error) {
    throw SceneFileError("/grading", error.what());
  }
}

engine::FillSpec read_fill(const json& item, const MaterialTable& materials,
                           const std::vector<engine::ClumpTemplate>& templates, const engine::Grading& grading) {
  engine::FillSpec fill;
  fill.grading = grading;
  fill.material = materials.index_of(item.at("material"), "/fill/material");
  if (const auto it = item.find("template"); it != item.end()) {
    fill.clump_template = template_index(*it, templates, "/fill/template");
  }
  const json& region = item.at("region");
  if (region.at("type") == "cylinder") {
    fill.region.shape = engine::FillRegion::Shape::Cylinder;
    if (!region.contains("base_centre") || !region.contains("radius"))
      throw SceneFileError("/fill/region", "a cylinder region needs base_centre and radius");
    fill.region.base_centre = vec3(region.at("base_centre"));
    fill.region.radius = region.at("radius").get<double>();
  } else {
    fill.region.shape = engine::FillRegion::Shape::Box;
    if (!region.contains("min") || !region.contains("max"))
      throw SceneFileError("/fill/region", "a box region needs min and max");
    fill.region.box_min = vec3(region.at("min"));
    fill.region.box_max = vec3(region.at("max"));
    if (!((fill.region.box_max - fill.region.box_min).array() > 0.0).all())
      throw SceneFileError("/fill/region/max", "must exceed min in every component");
  }
  const bool by_mass = item.contains("target_mass"), by_height = item.contains("target_height");
  if (by_mass == by_height) throw SceneFileError("/fill", "give exactly one of target_mass and target_height");
  read_optional(item, "target_mass", fill.target_mass);
  read_optional(item, "target_height", fill.target_height);
  if (const auto it = item.find("seed"); it != item.end()) fill.seed = it->get<std::uint64_t>();
  read_optional(item, "settle_kinetic_energy", fill.settle_kinetic_energy);
  read_optional(item, "max_duration", fill.max_duration);
  read_optional(item, "drop_speed", fill.drop_speed);
  return fill;
}

engine::Domain read_domain(const json& item) {
  engine::Domain domain;
  domain.min = vec3(item.at("min"));
  domain.max = vec3(item.at("max"));
  if (!(domain.min.array() < domain.max.array()).all()) {
    throw SceneFileError("/domain/max", "must exceed /domain/min in every component");
  }
  read_optional(item, "max_lost_fraction", domain.max_lost_fraction);
  return domain;
}

engine::TimeSettings read_time(const json& item) {
  engine::TimeSettings time;
  time.duration = item.at("duration").get<double>();
  if (const auto it = item.find("time_step"); it != item.end() && it->is_number()) {
    time.time_step = it->get<double>();
  }
  read_optional(item, "rayleigh_fraction", time.rayleigh_fraction);
  read_optional(item, "output_interval", time.output_interval);
  return time;
}

std::string read_bytes(const std::string& path) {
  // A folder opens as a stream on Linux and then reads as nothing; say what is actually wrong.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) throw SceneFileError("", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneFileError("", "cannot open the file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw SceneFileError("", "cannot read the file");
  return bytes.str();
}

}  // namespace

engine::Scene parse_scene_text(const std::string& text, const std::string& base_dir) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& error) {
    throw SceneFileError("", std::string("not valid JSON: ") + error.what());
  }
  return parse_scene(doc, base_dir);
}

engine::Scene parse_scene(const json& doc, const std::string& base_dir) {
  validate_against_schema(doc);
  check_finite(doc, "");

  engine::Scene scene;
  if (const auto it = doc.find("seed"); it != doc.end()) scene.seed = it->get<std::uint64_t>();
  read_optional(doc, "gravity", scene.gravity);
  scene.materials = read_materials(doc.at("materials"));
  const MaterialTable materials(scene.materials);
  scene.interactions = read_interactions(doc.at("interactions"), materials);
  if (const auto it = doc.find("templates"); it != doc.end()) scene.templates = read_templates(*it, base_dir);
  if (const auto it = doc.find("particles"); it != doc.end()) {
    scene.particles = read_particles(*it, materials, scene.templates);
  }
  if (const auto it = doc.find("fill"); it != doc.end()) {
    const engine::Grading grading =
        doc.contains("grading") ? read_grading(doc.at("grading")) : engine::special_grade_ballast();
    scene.fill = read_fill(*it, materials, scene.templates, grading);
  } else if (doc.contains("grading")) {
    throw SceneFileError("/grading", "a grading is used by 'fill', and this scene has none");
  }
  if (const auto it = doc.find("walls"); it != doc.end()) scene.walls = read_walls(*it, materials, base_dir);
  scene.domain = read_domain(doc.at("domain"));
  scene.time = read_time(doc.at("time"));
  if (const auto it = doc.find("neighbor"); it != doc.end()) {
    read_optional(*it, "skin_fraction", scene.neighbor.skin_fraction);
  }
  if (const auto it = doc.find("guards"); it != doc.end()) {
    read_optional(*it, "max_overlap_fraction", scene.guards.max_overlap_fraction);
  }
  if (const auto it = doc.find("threads"); it != doc.end()) scene.threads = it->get<int>();
  return scene;
}

SceneFile read_scene_file(const std::string& path) {
  SceneFile file;
  file.bytes = read_bytes(path);
  file.scene = parse_scene_text(file.bytes, std::filesystem::path(path).parent_path().string());
  return file;
}

engine::Scene load_scene_file(const std::string& path) { return read_scene_file(path).scene; }

}  // namespace ballast::scene

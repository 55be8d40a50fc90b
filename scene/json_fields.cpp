#include "scene/json_fields.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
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

namespace ballast::scene {

using nlohmann::json;

SceneFileError::SceneFileError(std::string pointer, std::string reason)
    : std::runtime_error((pointer.empty() ? std::string("(document)") : pointer) + ": " + reason),
      pointer_(std::move(pointer)),
      reason_(std::move(reason)) {}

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

namespace {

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

/// Deeper than any input of ours; a file nested further is refused before the recursion below can exhaust
/// the stack (a schema leaves some values open, such as free-form notes, so validation does not bound it).
constexpr int kMaxNesting = 64;

// Programmatically built documents can hold inf or NaN (parsed text cannot), which the schema's range checks
// let through. Run after validation.
void check_finite(const json& value, const std::string& pointer, int depth = 0) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    throw SceneFileError(pointer, "must be a finite number");
  }
  if ((value.is_object() || value.is_array()) && depth >= kMaxNesting) {
    throw SceneFileError(pointer, "nested more than " + std::to_string(kMaxNesting) + " levels deep");
  }
  if (value.is_object()) {
    for (const auto& [key, child] : value.items())
      check_finite(child, child_pointer(pointer, key), depth + 1);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      check_finite(value[i], child_pointer(pointer, i), depth + 1);
  }
}

}  // namespace

SchemaValidator::SchemaValidator(const std::string& schema_text,
                                 const std::map<std::string, std::string>& referenced)
    : schema_(std::make_unique<valijson::Schema>()) {
  const json doc = json::parse(schema_text);
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  // "$ref": "scene.schema.json#/..." is served from `referenced`, never from a file or the network.
  auto fetch = [&referenced](const std::string& uri) -> const json* {
    const auto it = referenced.find(uri);
    if (it == referenced.end())
      throw std::runtime_error("schema refers to an unknown document '" + uri + "'");
    return new json(json::parse(it->second));
  };
  auto release = [](const json* fetched) { delete fetched; };
  parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(doc), *schema_, fetch, release);
}

SchemaValidator::~SchemaValidator() = default;

void SchemaValidator::validate(const json& doc) const {
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  if (validator.validate(*schema_, valijson::adapters::NlohmannJsonAdapter(doc), &results)) {
    check_finite(doc, "");
    return;
  }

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
    read_rolling_conventions(item, pointer, interaction);
    out.push_back(interaction);
  }
  return out;
}

namespace {

// A named choice: the schema lists the same names as the engine's tables, so an unknown name only trips if
// the two drift apart.
template <typename E, typename Lookup>
void read_choice(const json& item, const std::string& pointer, const char* key, Lookup lookup, E& out) {
  const auto it = item.find(key);
  if (it == item.end()) return;
  const auto value = lookup(it->template get<std::string>());
  if (!value)
    throw SceneFileError(pointer + "/" + key, "unknown value '" + it->template get<std::string>() + "'");
  out = *value;
}

}  // namespace

void read_rolling_conventions(const json& item, const std::string& pointer, engine::Interaction& out) {
  read_choice(item, pointer, "rolling_model", engine::rolling_model_from_name, out.rolling_model);
  read_choice(item, pointer, "rolling_lever", engine::rolling_lever_from_name, out.rolling_lever);
  read_choice(item, pointer, "rolling_stiffness_basis", engine::rolling_stiffness_basis_from_name,
              out.rolling_stiffness_basis);
  read_choice(item, pointer, "rolling_limit_force", engine::rolling_limit_force_from_name,
              out.rolling_limit_force);
  read_choice(item, pointer, "tangential_spring", engine::tangential_spring_from_name, out.tangential_spring);
  if (const auto it = item.find("rolling_torque_cap"); it != item.end())
    out.rolling_torque_cap = it->get<bool>();
  if (const auto it = item.find("rolling_stiffness"); it != item.end())
    out.rolling_stiffness = it->get<double>();
  read_optional(item, "rolling_damping_ratio", out.rolling_damping_ratio);
  if (const auto it = item.find("rolling_stiffness_factor"); it != item.end()) {
    // epsd fixes Ai et al.'s 2.25; a factor given to another model would silently do nothing.
    if (out.rolling_model != engine::RollingModel::ElasticPlasticScaled) {
      throw SceneFileError(pointer + "/rolling_stiffness_factor",
                           "only the 'epsd3' rolling model takes a stiffness factor (epsd uses 2.25)");
    }
    out.rolling_stiffness_factor = it->get<double>();
  }
}

json rolling_conventions_json(const engine::Interaction& i) {
  json out = {{"rolling_model", engine::rolling_model_name(i.rolling_model)},
              {"tangential_spring", engine::tangential_spring_name(i.tangential_spring)}};
  if (i.rolling_model == engine::RollingModel::None) return out;
  out["rolling_lever"] = engine::rolling_lever_name(i.rolling_lever);
  if (i.rolling_model == engine::RollingModel::ConstantTorque) {
    out["rolling_torque_cap"] = i.rolling_torque_cap;
    return out;
  }
  out["rolling_limit_force"] = engine::rolling_limit_force_name(i.rolling_limit_force);
  if (i.rolling_stiffness) out["rolling_stiffness"] = *i.rolling_stiffness;
  if (i.rolling_model != engine::RollingModel::ElasticPlasticNoDashpot) {
    out["rolling_damping_ratio"] = i.rolling_damping_ratio;
    out["rolling_stiffness_basis"] = engine::rolling_stiffness_basis_name(i.rolling_stiffness_basis);
    out["rolling_stiffness_factor"] =
        i.rolling_model == engine::RollingModel::ElasticPlasticScaled ? i.rolling_stiffness_factor : 2.25;
  }
  return out;
}

/// The templates, in the JSON object's order (their indices in Scene::templates): given as spheres, or
/// as a stone mesh or built-in shape filled with spheres here.
std::vector<engine::ClumpTemplate> read_templates(const json& templates, const std::string& base_dir) {
  std::vector<engine::ClumpTemplate> out;
  for (const auto& [name, item] : templates.items()) {
    const std::string pointer = child_pointer("/templates", name);
    const int forms =
        int(item.contains("spheres")) + int(item.contains("stl")) + int(item.contains("builtin"));
    if (forms != 1) throw SceneFileError(pointer, "give exactly one of 'spheres', 'stl' and 'builtin'");
    if (item.contains("spheres")) {
      for (const char* mesh_only : {"scale", "fill_spheres", "fill_min_radius_ratio"}) {
        if (item.contains(mesh_only))
          throw SceneFileError(pointer + "/" + mesh_only, "applies to 'stl' or 'builtin' only");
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
    read_optional(item, "fill_min_radius_ratio", settings.min_radius_ratio);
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

namespace {
std::vector<double> numbers(const json& array) { return array.get<std::vector<double>>(); }
}  // namespace

engine::Grading read_grading(const json& item) {
  const bool curve = item.contains("sieve_sizes") || item.contains("passing_pct");
  const bool classes = item.contains("sizes") || item.contains("mass_fractions");
  if (curve == classes) {
    throw SceneFileError("/grading",
                         "give either sieve_sizes with passing_pct, or sizes with mass_fractions");
  }
  const std::string source = item.value("source", std::string("scene file"));
  try {
    if (curve) {
      if (!item.contains("sieve_sizes") || !item.contains("passing_pct"))
        throw SceneFileError("/grading", "a sieve curve needs both sieve_sizes and passing_pct");
      return engine::grading_from_sieve_curve(numbers(item.at("sieve_sizes")),
                                              numbers(item.at("passing_pct")), source);
    }
    if (!item.contains("sizes") || !item.contains("mass_fractions"))
      throw SceneFileError("/grading", "size classes need both sizes and mass_fractions");
    return engine::grading_from_size_classes(numbers(item.at("sizes")), numbers(item.at("mass_fractions")),
                                             source);
  } catch (const engine::SceneError& error) {
    throw SceneFileError("/grading", error.what());
  }
}

const json& object_or_empty(const json& doc, const char* key) {
  static const json empty = json::object();
  const auto it = doc.find(key);
  return it == doc.end() ? empty : *it;
}

void read_material_overrides(const json& materials, double youngs_modulus, std::map<std::string, engine::Material>& known) {
  for (const auto& [name, item] : materials.items()) {
    engine::Material& m = known.try_emplace(name, engine::Material{name, 2600.0, youngs_modulus, 0.24}).first->second;
    read_optional(item, "density", m.density);
    read_optional(item, "youngs_modulus", m.youngs_modulus);
    read_optional(item, "poisson_ratio", m.poisson_ratio);
  }
}

void apply_interaction_overrides(const json& interactions, const std::vector<engine::Material>& materials,
                                 std::vector<engine::Interaction>& pairs) {
  for (const engine::Interaction& given : read_interactions(interactions, MaterialTable(materials))) {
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

engine::Interaction read_ballast_parameters(const json& doc, std::uint32_t ballast_material) {
  const json& p = object_or_empty(doc, "parameters");
  engine::Interaction ballast;
  ballast.material_a = ballast.material_b = ballast_material;
  ballast.restitution = p.value("restitution", 0.72);
  ballast.static_friction = p.value("static_friction", 0.56);
  ballast.rolling_friction = p.value("rolling_friction", 0.27);
  read_rolling_conventions(p, "/parameters", ballast);
  return ballast;
}

json parse_json_bytes(const std::string& bytes) {
  try {
    return json::parse(bytes);
  } catch (const json::exception& error) {
    throw SceneFileError("", std::string("not valid JSON: ") + error.what());
  }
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

}  // namespace ballast::scene

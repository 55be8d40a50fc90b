#pragma once
/// The pieces every JSON input file of `ballast` shares (scene files, repose configs): schema validation with
/// JSON-pointer errors, vectors, materials by name, interactions, templates and gradings.
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/grading.hpp"
#include "engine/material.hpp"
#include "engine/scene.hpp"
#include "engine/vec.hpp"

namespace valijson {
class Schema;
}

namespace ballast::scene {

/// An input file that cannot be used, located by the JSON pointer of the offending value.
class SceneFileError : public std::runtime_error {
 public:
  /// `pointer` is an RFC 6901 JSON pointer ("" for the whole document); what() is "pointer: reason", with
  /// "(document)" standing for the empty pointer so that the message never starts with a bare colon.
  SceneFileError(std::string pointer, std::string reason);
  /// The JSON pointer of the offending value, such as "/particles/0/radius"; "" for the whole document.
  const std::string& pointer() const { return pointer_; }
  /// Why the value was refused.
  const std::string& reason() const { return reason_; }

 private:
  std::string pointer_, reason_;
};

/// A JSON Schema (draft 7) compiled once, and validation against it.
class SchemaValidator {
 public:
  /// Compiles the schema text; documents its "$ref"s name are looked up in `referenced` (URI -> text).
  /// Throws std::runtime_error for invalid JSON or an unknown referenced document.
  explicit SchemaValidator(const std::string& schema_text,
                           const std::map<std::string, std::string>& referenced = {});
  ~SchemaValidator();
  /// Throws SceneFileError at the most specific offending value (an unknown property name wins over the
  /// missing required one a misspelling also causes), then rejects non-finite numbers, which documents built
  /// in code can hold and range checks let through.
  void validate(const nlohmann::json& doc) const;

 private:
  std::unique_ptr<valijson::Schema> schema_;
};

/// Appends one reference token to a JSON pointer, escaped as RFC 6901 says.
std::string child_pointer(const std::string& pointer, const std::string& token);
/// Appends an array index to a JSON pointer.
std::string child_pointer(const std::string& pointer, std::size_t index);

/// A JSON array of three numbers as a vector.
engine::Vec3 vec3(const nlohmann::json& value);
/// Optional fields overwrite the engine's defaults only when present, so the defaults live in one place.
void read_optional(const nlohmann::json& object, const char* key, double& out);
/// The same for a vector field.
void read_optional(const nlohmann::json& object, const char* key, engine::Vec3& out);
/// A non-zero vector, normalised; refused at `pointer` if zero.
engine::Vec3 unit_vector(const nlohmann::json& value, const std::string& pointer);

/// Material names to their indices in a material list.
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
  std::uint32_t index_of(const nlohmann::json& name, const std::string& pointer) const {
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

/// The interactions array at "/interactions": material names resolved, duplicates refused.
std::vector<engine::Interaction> read_interactions(const nlohmann::json& interactions,
                                                   const MaterialTable& materials);
/// The rolling model and its conventions ("rolling_model", "rolling_lever", "rolling_torque_cap",
/// "rolling_stiffness_basis", "rolling_stiffness_factor", "rolling_limit_force", "rolling_damping_ratio",
/// "rolling_stiffness") of an interaction or a repose config's "parameters", over what `out` holds.
void read_rolling_conventions(const nlohmann::json& item, const std::string& pointer,
                              engine::Interaction& out);
/// The ballast-ballast pair of a test config's "parameters" (defaults: the paper's optimum, restitution 0.72,
/// static friction 0.56, rolling friction 0.27) with its rolling conventions.
engine::Interaction read_ballast_parameters(const nlohmann::json& doc, std::uint32_t ballast_material);
/// The same fields of an interaction, every one that its rolling model reads, so a result names the
/// conventions it ran under.
nlohmann::json rolling_conventions_json(const engine::Interaction& interaction);

/// The templates object at "/templates", in the object's order: given as spheres, or as a stone mesh (paths
/// relative to `base_dir`) or built-in shape filled with spheres here.
std::vector<engine::ClumpTemplate> read_templates(const nlohmann::json& templates,
                                                  const std::string& base_dir);

/// The index of the template a name refers to, or a refusal at `pointer`.
std::int32_t template_index(const nlohmann::json& name_value,
                            const std::vector<engine::ClumpTemplate>& templates, const std::string& pointer);

/// The grading object at "/grading": a sieve curve or size classes.
engine::Grading read_grading(const nlohmann::json& item);

/// `doc[key]`, or an empty object when the key is absent (optional sections of a config).
const nlohmann::json& object_or_empty(const nlohmann::json& doc, const char* key);

/// A config's "materials" object applied over `known` (name -> material): a named material's given fields
/// replace the default's, and a new name adds a material of 2600 kg/m^3, `youngs_modulus` and nu 0.24.
void read_material_overrides(const nlohmann::json& materials, double youngs_modulus,
                             std::map<std::string, engine::Material>& known);

/// A config's "interactions" array over the pairs its sections set: each entry replaces the pair of the same
/// two materials, or is added.
void apply_interaction_overrides(const nlohmann::json& interactions, const std::vector<engine::Material>& materials,
                                 std::vector<engine::Interaction>& pairs);

/// A config file's bytes as JSON; refused (pointer "") when they are not valid JSON.
nlohmann::json parse_json_bytes(const std::string& bytes);

/// A file's bytes; refused (pointer "") when it is a folder or cannot be read.
std::string read_bytes(const std::string& path);

}  // namespace ballast::scene

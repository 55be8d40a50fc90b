#pragma once
/// Reading scene files: JSON text -> schema validation -> semantic checks -> engine::Scene.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "engine/scene.hpp"
#include "scene/json_fields.hpp"

namespace ballast::scene {

/// Parses and checks a whole scene given as JSON text; mesh paths are relative to `base_dir`.
/// Throws SceneFileError for malformed JSON and for everything parse_scene refuses.
engine::Scene parse_scene_text(const std::string& text, const std::string& base_dir);

/// Validates `doc` against the scene schema, then checks what the schema cannot express (material names,
/// duplicate interactions, zero vectors, readable STL files) and builds the scene. Mesh paths are relative to
/// `base_dir` unless absolute. Throws SceneFileError pointing at the first offending value.
engine::Scene parse_scene(const nlohmann::json& doc, const std::string& base_dir);

/// A scene file's exact bytes (to hash and store beside results) and the scene they describe.
struct SceneFile {
  std::string bytes;
  engine::Scene scene;
};

/// Reads a scene file once, then validates and converts it; mesh paths are relative to the file's folder.
/// Throws SceneFileError (pointer "" when the file cannot be read).
SceneFile read_scene_file(const std::string& path);

/// read_scene_file(path).scene.
engine::Scene load_scene_file(const std::string& path);

}  // namespace ballast::scene

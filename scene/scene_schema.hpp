#pragma once
/// The scene-file JSON Schema (schemas/scene.schema.json), embedded at build time.
#include <string>

namespace ballast::scene {

/// The text of schemas/scene.schema.json as it was when the library was built.
const std::string& scene_schema_text();

}  // namespace ballast::scene

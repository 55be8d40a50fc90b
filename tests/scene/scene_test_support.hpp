#pragma once
// Helpers shared by the scene-file tests.
#include <string>

#include "scene/scene_loader.hpp"

namespace ballast::test {

/// The loader's refusal of `doc` (pointer and reason), or "accepted".
inline std::string refusal(const nlohmann::json& doc, const std::string& base_dir = ".") {
  try {
    scene::parse_scene(doc, base_dir);
  } catch (const scene::SceneFileError& error) {
    return error.what();
  }
  return "accepted";
}

}  // namespace ballast::test

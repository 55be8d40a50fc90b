// libFuzzer target: a scene file's text, parsed and validated as `ballast run` reads it. Any input must
// come back as a Scene or a SceneFileError, never a crash, a hang or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/errors.hpp"
#include "scene/json_fields.hpp"
#include "scene/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ballast::scene::parse_scene_text(text, "/nonexistent");
  } catch (const ballast::scene::SceneFileError&) {
  } catch (const ballast::engine::SceneError&) {
  }
  return 0;
}

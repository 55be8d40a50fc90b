// libFuzzer target: a repose config's text, parsed and validated as `ballast repose` reads it (STL paths
// lead nowhere: the folder does not exist).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/errors.hpp"
#include "scene/json_fields.hpp"
#include "scene/repose_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded()) return 0;
  try {
    ballast::scene::parse_repose_config(doc, "/nonexistent");
  } catch (const ballast::scene::SceneFileError&) {
  } catch (const ballast::engine::SceneError&) {
  }
  return 0;
}

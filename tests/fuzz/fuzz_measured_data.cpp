// libFuzzer target: a measured data set (or a lab_repose file), parsed, grouped into conditions and checked,
// then the observables of every heap computed as the loop computes them.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/errors.hpp"
#include "loop/observables.hpp"
#include "scene/json_fields.hpp"
#include "scene/measured_data.hpp"
#include "stats/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded()) return 0;
  try {
    const ballast::scene::MeasuredDataSet set = ballast::scene::parse_measured_data(doc, "/nonexistent");
    for (const auto& condition : set.conditions) {
      for (const auto& heap : condition.heaps) ballast::loop::observe_heap(heap.height_m, heap.radii_m);
    }
  } catch (const ballast::scene::SceneFileError&) {
  } catch (const ballast::engine::SceneError&) {
  } catch (const ballast::stats::InputError&) {
  }
  return 0;
}

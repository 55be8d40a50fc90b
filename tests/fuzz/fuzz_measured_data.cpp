// libFuzzer target: a measured data set (or a lab_repose file), parsed, grouped into conditions and checked,
// then the observables of every heap computed as the loop computes them; and the same bytes read as lateral
// rounds (`ballast lateral --measured`), each round set beside a short straight curve.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/errors.hpp"
#include "loop/lateral_rounds.hpp"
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
  try {
    const ballast::scene::MeasuredRounds rounds = ballast::scene::parse_measured_rounds(doc, "/nonexistent");
    ballast::engine::LateralResult result;
    for (int k = 1; k <= 4; ++k) {
      ballast::engine::LateralSample s;
      s.displacement = 0.001 * k;
      s.lateral_force = 100.0 * k;
      result.curve.push_back(s);
    }
    (void)ballast::loop::rounds_json(rounds, ballast::loop::compare_rounds(result, rounds, doc.value("declared", nlohmann::json::object())));
  } catch (const ballast::scene::SceneFileError&) {
  } catch (const ballast::engine::SceneError&) {
  }
  return 0;
}

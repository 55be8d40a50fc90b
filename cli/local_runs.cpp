#include "cli/local_runs.hpp"

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <thread>

#include "cli/commands.hpp"
#include "engine/errors.hpp"
#include "engine/repose_test.hpp"
#include "scene/json_fields.hpp"
#include "scene/repose_config.hpp"

namespace ballast::cli {

using nlohmann::json;

json json_argument(const std::string& text, const std::string& what) {
  try {
    if (!text.empty() && text.front() == '{') return json::parse(text);
    return json::parse(scene::read_bytes(text));
  } catch (const json::exception& error) {
    throw UsageError(what + ": not valid JSON: " + error.what());
  } catch (const scene::SceneFileError& error) {
    throw UsageError(what + ": " + error.what());
  }
}

std::vector<LocalHeap> run_repose_configs(const std::vector<json>& configs, const std::string& base_dir,
                                          int jobs) {
  std::vector<engine::ReposeTest> tests;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    try {
      tests.push_back(scene::parse_repose_config(configs[k], base_dir).test);
    } catch (const scene::SceneFileError& error) {
      throw SceneInputError("run " + std::to_string(k + 1) + "'s config " + error.what());
    }
    tests.back().threads = 1;
  }
  std::vector<LocalHeap> heaps(configs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  auto work = [&] {
    for (std::size_t k = next++; k < tests.size(); k = next++) {
      LocalHeap& h = heaps[k];
      const auto start = std::chrono::steady_clock::now();
      try {
        const engine::ReposeResult r = engine::run_repose_test(tests[k]);
        h.heap = r.heap.heap;
        h.height_m = r.heap.apex_height;
        h.radii_m = r.heap.base_radii;
        if (!h.heap) h.reason = r.heap.reason;
      } catch (const std::exception& error) {
        h.reason = error.what();
      }
      h.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard lock(print);
      std::cerr << "run " << ++done << " of " << tests.size() << ": "
                << (h.heap ? "H = " + std::to_string(h.height_m) + " m" : "no heap (" + h.reason + ")")
                << ", " << h.wall_time << " s\n";
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  return heaps;
}

}  // namespace ballast::cli

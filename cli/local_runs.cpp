#include "cli/local_runs.hpp"

#include <atomic>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "cli/commands.hpp"
#include "engine/errors.hpp"
#include "engine/lateral_test.hpp"
#include "engine/repose_test.hpp"
#include "scene/json_fields.hpp"
#include "scene/lateral_config.hpp"
#include "scene/repose_config.hpp"

namespace ballast::cli {

using nlohmann::json;

int default_jobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void write_json(const std::string& path, const json& doc) {
  const std::string part = path + ".part";
  {
    std::ofstream out(part);
    out << doc.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + part);
  }
  std::filesystem::rename(part, path);
}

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

namespace {

// Runs run(k) for k in [0, count) on `jobs` threads; `line(k)` is what run k's progress line says of it.
template <class Run, class Line>
void run_pool(std::size_t count, int jobs, const Run& run, const Line& line) {
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  auto work = [&] {
    for (std::size_t k = next++; k < count; k = next++) {
      run(k);
      std::lock_guard lock(print);
      std::cerr << "run " << ++done << " of " << count << ": " << line(k) << "\n";
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
}

// Each config's test, parsed by `parse` (STL paths relative to `base_dir`) to run on one engine thread; a
// refused config names its run.
template <class Parse>
auto parse_tests(const std::vector<json>& configs, const std::string& base_dir, const Parse& parse) {
  std::vector<decltype(parse(configs.front(), base_dir).test)> tests;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    try {
      tests.push_back(parse(configs[k], base_dir).test);
    } catch (const scene::SceneFileError& error) {
      throw SceneInputError("run " + std::to_string(k + 1) + "'s config " + error.what());
    }
    tests.back().threads = 1;
  }
  return tests;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::vector<LocalHeap> run_repose_configs(const std::vector<json>& configs, const std::string& base_dir,
                                          int jobs) {
  const std::vector<engine::ReposeTest> tests = parse_tests(configs, base_dir, scene::parse_repose_config);
  std::vector<LocalHeap> heaps(configs.size());
  const auto run = [&](std::size_t k) {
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
    h.wall_time = seconds_since(start);
  };
  const auto line = [&](std::size_t k) {
    const LocalHeap& h = heaps[k];
    return (h.heap ? "H = " + std::to_string(h.height_m) + " m" : "no heap (" + h.reason + ")") + ", " +
           std::to_string(h.wall_time) + " s";
  };
  run_pool(tests.size(), jobs, run, line);
  return heaps;
}

std::vector<LocalPush> run_lateral_configs(const std::vector<json>& configs, const std::string& base_dir, int jobs) {
  const std::vector<engine::LateralTest> tests = parse_tests(configs, base_dir, scene::parse_lateral_config);
  std::vector<LocalPush> pushes(configs.size());
  const auto run = [&](std::size_t k) {
    LocalPush& p = pushes[k];
    const auto start = std::chrono::steady_clock::now();
    try {
      const engine::LateralResult r = engine::run_lateral_test(tests[k]);
      for (const engine::LateralSample& s : r.curve) {
        p.displacement_m.push_back(s.displacement);
        p.force_n.push_back(s.lateral_force);
      }
      p.pushed = true;
    } catch (const std::exception& error) {
      p.reason = error.what();
    }
    p.wall_time = seconds_since(start);
  };
  const auto line = [&](std::size_t k) {
    const LocalPush& p = pushes[k];
    std::string what = "stopped (" + p.reason + ")";
    if (p.pushed && !p.force_n.empty())
      what = "pushed " + std::to_string(p.displacement_m.back() * 1000.0) + " mm, last " +
             std::to_string(p.force_n.back()) + " N";
    return what + ", " + std::to_string(p.wall_time) + " s";
  };
  run_pool(tests.size(), jobs, run, line);
  return pushes;
}

}  // namespace ballast::cli

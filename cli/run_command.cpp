// `ballast run`: load a scene, run it with progress on stderr, store the result folder.
#include <filesystem>
#include <functional>
#include <iostream>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/simulation.hpp"
#include "scene/result_writer.hpp"
#include "scene/sha256.hpp"

namespace ballast::cli {

namespace {

/// Prints a line to stderr each time the simulated time passes another 5% of the duration. A scene with a
/// fill runs for an unknown time before its timed part, so its lines come every 0.25 s without a percentage.
class ProgressReporter {
 public:
  ProgressReporter(double duration, bool fill_first)
      : duration_(duration), step_(fill_first ? 0.25 : 0.05 * duration), fill_first_(fill_first) {}

  void operator()(const engine::Simulation& simulation) {
    const double time = simulation.time();
    if (time < next_report_) return;
    // Skip the thresholds already passed, so a coarse output interval gives one line, not a burst.
    while (next_report_ <= time) next_report_ += step_;
    const engine::ParticleArrays& particles = simulation.particles();
    const std::size_t active =
        std::accumulate(particles.active.begin(), particles.active.end(), std::size_t{0});
    std::cerr << "t = " << time << " s";
    if (!fill_first_) std::cerr << " (" << static_cast<int>(100.0 * time / duration_ + 0.5) << "%)";
    std::cerr << ", " << simulation.steps() << " steps, kinetic energy " << simulation.kinetic_energy() << " J, "
              << active << "/" << particles.size() << " particles active\n";
  }

 private:
  double duration_;
  double step_;
  bool fill_first_;
  double next_report_ = 0.0;
};

}  // namespace

int run_command(const std::vector<std::string>& args) {
  std::optional<std::string> scene_path;
  std::string out_dir = "result";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out") {
      if (i + 1 == args.size()) throw UsageError("--out needs a folder");
      out_dir = args[++i];
    } else if (args[i].rfind("--out=", 0) == 0) {
      out_dir = args[i].substr(6);
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw UsageError("run: unknown option '" + args[i] + "'");
    } else if (scene_path) {
      throw UsageError("run takes one scene file");
    } else {
      scene_path = args[i];
    }
  }
  if (!scene_path) throw UsageError("run needs a scene file");
  if (out_dir.empty()) throw UsageError("--out needs a folder");

  const scene::SceneFile loaded = load_scene(*scene_path);
  ProgressReporter progress(loaded.scene.time.duration, loaded.scene.fill.has_value());
  const engine::RunResult result = engine::run_scene(loaded.scene, std::ref(progress));
  // result.json goes last: once it exists, the folder is complete.
  scene::write_scene_copy(out_dir, loaded.bytes);
  scene::write_result(out_dir, result, scene::sha256_hex(loaded.bytes), loaded.scene.templates);
  std::cout << (std::filesystem::path(out_dir) / "result.json").string() << "\n";
  return kExitOk;
}

}  // namespace ballast::cli

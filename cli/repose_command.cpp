// `ballast repose`: run the injection repose test from a config, with progress on stderr, and store the
// result folder.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/test_run_options.hpp"
#include "engine/repose_test.hpp"
#include "scene/repose_config.hpp"
#include "scene/repose_result_writer.hpp"
#include "scene/sha256.hpp"

namespace ballast::cli {

namespace {

// Kinetic energy per kilogram of the active bodies, the quantity the fill and settle thresholds compare.
double kinetic_energy_per_mass(const engine::Simulation& sim) {
  const engine::ParticleArrays& b = sim.particles();
  double mass = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) mass += b.active[i] ? b.mass[i] : 0.0;
  return mass > 0.0 ? sim.kinetic_energy() / mass : 0.0;
}

/// One stderr line per phase change and then every `interval` s of simulated time: the phase, the time,
/// the cylinder's lift, how many particles still move and their kinetic energy.
class ReposeProgressReporter {
 public:
  explicit ReposeProgressReporter(double interval) : interval_(interval) {}

  void operator()(engine::ReposePhase phase, const engine::Simulation& sim) {
    if (phase == last_phase_ && sim.time() < next_report_) return;
    last_phase_ = phase;
    next_report_ = sim.time() + interval_;
    std::cerr << engine::phase_name(phase) << ": t = " << sim.time() << " s, cylinder lifted "
              << sim.wall_displacement(1).z() * 1000.0 << " mm, " << engine::moving_bodies(sim) << " of "
              << sim.particles().size() << " particles moving, kinetic energy " << kinetic_energy_per_mass(sim)
              << " J/kg\n";
  }

 private:
  double interval_;
  std::optional<engine::ReposePhase> last_phase_;
  double next_report_ = 0.0;
};

}  // namespace

int repose_command(const std::vector<std::string>& args) {
  const TestRunOptions options = parse_test_run_options(args, "repose");
  const std::string& out_dir = options.out_dir;
  const std::string* config_path = &options.config_path;
  scene::ReposeConfigFile file;
  try {
    file = scene::read_repose_config(*config_path);
  } catch (const scene::SceneFileError& error) {
    throw SceneInputError("config " + *config_path + ": " + error.what());
  }
  engine::ReposeTest& test = file.config.test;
  // A run killed part way resumes when started again with the same --out (and the same config).
  if (options.checkpoints) {
    test.checkpoint_file = prepare_checkpoint(options);
    test.checkpoint_key = scene::sha256_hex(file.bytes);
    if (options.checkpoint_interval) test.checkpoint_interval = *options.checkpoint_interval;
  }
  std::cerr << "repose test: " << test.cylinder_diameter * 1000.0 << " x " << test.cylinder_height * 1000.0
            << " mm cylinder lifted at " << test.lift_speed * 1000.0 << " mm/s, shape " << file.config.shape
            << ", E = " << test.materials[engine::kReposeBallast].youngs_modulus << " Pa, seed " << test.seed << "\n";
  ReposeProgressReporter progress(0.5);
  const engine::ReposeResult result = engine::run_repose_test(test, std::ref(progress));
  scene::write_repose_result(out_dir, result, file.config, file.bytes, scene::sha256_hex(file.bytes));
  if (result.heap.heap) {
    std::cerr << "angle of repose " << result.heap.angle_of_repose_deg << " deg (slope fit "
              << result.heap.slope_fit_angle_deg << " deg), " << result.body_count << " particles, "
              << result.wall_time << " s\n";
  } else {
    std::cerr << "no heap: " << result.heap.reason << "\n";
  }
  std::cout << (std::filesystem::path(out_dir) / "result.json").string() << "\n";
  return kExitOk;
}

}  // namespace ballast::cli

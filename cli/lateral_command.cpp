// `ballast lateral`: the lateral resistance test from a config, with progress on stderr, and its result
// folder.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/test_run_options.hpp"
#include "engine/lateral_test.hpp"
#include "loop/lateral_rounds.hpp"
#include "scene/json_fields.hpp"
#include "scene/lateral_config.hpp"
#include "scene/lateral_result_writer.hpp"
#include "scene/measured_data.hpp"
#include "scene/sha256.hpp"

namespace ballast::cli {

namespace {

/// One stderr line per phase change and then every `interval` s of simulated time: the phase, the time,
/// the particles, and during the push the pushed sleeper's displacement and the bed's resistance.
class LateralProgressReporter {
 public:
  LateralProgressReporter(double interval, std::size_t pushed_wall) : interval_(interval), pushed_(pushed_wall) {}

  void operator()(engine::LateralPhase phase, const engine::Simulation& sim) {
    if (phase == last_phase_ && sim.time() < next_report_) return;
    if (phase != last_phase_) push_origin_ = sim.wall_displacement(pushed_).x();
    last_phase_ = phase;
    next_report_ = sim.time() + interval_;
    std::cerr << engine::phase_name(phase) << ": t = " << sim.time() << " s, " << std::count(sim.particles().active.begin(), sim.particles().active.end(), std::uint8_t{1})
              << " particles";
    if (phase == engine::LateralPhase::Push) {
      std::cerr << ", sleeper moved " << (sim.wall_displacement(pushed_).x() - push_origin_) * 1000.0
                << " mm, resistance " << -sim.wall_loads()[pushed_].force.x() << " N";
    }
    std::cerr << "\n";
  }

 private:
  double interval_;
  std::size_t pushed_;
  std::optional<engine::LateralPhase> last_phase_;
  double next_report_ = 0.0, push_origin_ = 0.0;
};

}  // namespace

int lateral_command(const std::vector<std::string>& args) {
  const TestRunOptions options = parse_test_run_options(args, "lateral");
  scene::LateralConfigFile file;
  try {
    file = scene::read_lateral_config(options.config_path);
  } catch (const scene::SceneFileError& error) {
    throw SceneInputError("config " + options.config_path + ": " + error.what());
  }
  engine::LateralTest& test = file.config.test;
  const std::string sha = scene::sha256_hex(file.bytes);
  // Read before the hours of the run, so that a bad file is refused at once.
  std::optional<scene::MeasuredRounds> rounds;
  if (options.measured_path) {
    try {
      rounds = scene::read_measured_rounds(*options.measured_path);
    } catch (const scene::SceneFileError& error) {
      throw SceneInputError("measured data " + *options.measured_path + ": " + error.what());
    }
  }
  // A run killed part way resumes when started again with the same --out (and the same config).
  if (options.checkpoints) {
    test.checkpoint_file = prepare_checkpoint(options);
    test.checkpoint_key = sha;
    if (options.checkpoint_interval) test.checkpoint_interval = *options.checkpoint_interval;
  }
  std::cerr << "lateral test: " << test.bed.sleepers << " sleeper(s) " << test.sleeper.length << " m long, about "
            << static_cast<long>(engine::expected_bed_particles(test)) << " particles of " << file.config.shape
            << ", pushed " << test.push.distance * 1000.0 << " mm at " << test.push.speed * 1000.0 << " mm/s, E = "
            << test.materials[engine::kLateralBallast].youngs_modulus << " Pa, seed " << test.seed << "\n";
  const std::size_t pushed = engine::lateral_sleeper_wall(test, test.bed.sleepers / 2);
  LateralProgressReporter progress(test.push.distance / test.push.speed / 10.0, pushed);
  const engine::LateralResult result = engine::run_lateral_test(test, std::ref(progress));
  nlohmann::json measured;
  if (rounds) {
    const std::vector<loop::RoundComparison> comparisons =
        loop::compare_rounds(result, *rounds, scene::parse_json_bytes(file.bytes));
    measured = loop::rounds_json(*rounds, comparisons);
    for (const loop::RoundComparison& c : comparisons) {
      std::cerr << "measured round " << c.label << ": " << c.points << " readings compared";
      if (c.rmse_n) std::cerr << ", RMSE " << *c.rmse_n << " N";
      if (c.measured_at_2mm_n) std::cerr << ", " << *c.measured_at_2mm_n << " N at 2 mm";
      if (!c.differing_fields.empty()) std::cerr << " (declares other " << c.differing_fields.front() << ")";
      std::cerr << "\n";
    }
  }
  scene::write_lateral_result(options.out_dir, result, file.config, file.bytes, sha, measured);
  for (const engine::LateralReading& r : result.readings)
    std::cerr << "resistance at " << r.displacement * 1000.0 << " mm: " << r.force << " N\n";
  std::cerr << "plateau " << result.plateau << " N; bed " << result.body_count << " particles, surface layer "
            << result.density.surface_layer << " kg/m^3 (target " << file.config.target_bulk_density << "); "
            << result.wall_time << " s\n";
  std::cout << (std::filesystem::path(options.out_dir) / "result.json").string() << "\n";
  return kExitOk;
}

}  // namespace ballast::cli

// Repose benchmark: the full-size injection test (250 x 900 mm cylinder, special-grade ballast, lifted at
// 10 mm/s, E = 5.45e8 Pa) at the paper's optimum (e 0.72, mu_s 0.56, mu_r 0.27), from the same defaults as
// `ballast repose`. Prints wall time, sphere-steps per second and the angle.
//
//   ballast_bench_repose [--shape sphere|ballast_blocky|...] [--threads N] [--seed N] [--lift-speed-mm-s N]
//                        [--runs N]
//
// --runs N starts N tests at once (seeds seed .. seed + N - 1, each of --threads threads), as the job
// service runs a calibration's design points on its workers, and prints each run and their throughput
// together: the figure to set beside one run of N threads.
//
// The peer: LIGGGHTS 3.8 on this machine runs a 916-sphere column in a lifted 250 mm mesh tube
// (E = 5.45e8 Pa, dt = 3e-5 s, 10 mm/s) at about 2.4 M sphere-steps/s on one core.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_scene.hpp"
#include "engine/repose_test.hpp"
#include "scene/repose_config.hpp"

using namespace ballast;

namespace {

// Wall time and sphere-steps per phase, from the test's progress reports, to show where the time goes.
struct PhaseTally {
  double seconds = 0.0, sphere_steps = 0.0;
};

struct Run {
  long seed = 0;
  engine::ReposeResult result;
  PhaseTally phases[3];
  std::string error;
};

void run_test(const nlohmann::json& config, Run& run) {
  try {
    const scene::ReposeConfig parsed = scene::parse_repose_config(config, ".");
    auto last_wall = std::chrono::steady_clock::now();
    std::uint64_t last_steps = 0;
    run.result = engine::run_repose_test(parsed.test, [&](engine::ReposePhase phase, const engine::Simulation& sim) {
      const auto now = std::chrono::steady_clock::now();
      std::size_t active = 0;
      for (std::uint8_t a : sim.spheres().active) active += a;
      PhaseTally& t = run.phases[static_cast<int>(phase)];
      t.seconds += std::chrono::duration<double>(now - last_wall).count();
      t.sphere_steps += static_cast<double>(sim.steps() - last_steps) * static_cast<double>(active);
      last_wall = now;
      last_steps = sim.steps();
    });
  } catch (const std::exception& e) {
    run.error = e.what();
  }
}

void print_run(const Run& run, const char* prefix) {
  if (!run.error.empty()) {
    std::printf("%serror: %s\n", prefix, run.error.c_str());
    return;
  }
  const engine::ReposeResult& r = run.result;
  std::printf("%sparticles %zu (%zu spheres), mass %.2f kg, time step %.3g s, %llu steps, %.2f s simulated\n", prefix,
              r.body_count, r.sphere_count, r.mass, r.time_step, static_cast<unsigned long long>(r.steps),
              r.simulated_time);
  std::printf("%swall time %.1f s  (%.1f min), %.2f M sphere-steps/s\n", prefix, r.wall_time, r.wall_time / 60.0,
              r.sphere_steps / r.wall_time / 1e6);
  for (engine::ReposePhase phase : {engine::ReposePhase::Fill, engine::ReposePhase::Lift, engine::ReposePhase::Settle}) {
    const PhaseTally& t = run.phases[static_cast<int>(phase)];
    std::printf("%s  %-6s %7.1f s wall, %6.2f M sphere-steps/s\n", prefix, engine::phase_name(phase), t.seconds,
                t.seconds > 0.0 ? t.sphere_steps / t.seconds / 1e6 : 0.0);
  }
  if (r.heap.heap) {
    std::printf("%sangle of repose %.2f deg (slope fit %.2f deg), H %.3f m, L %.3f %.3f %.3f %.3f m, static %s\n",
                prefix, r.heap.angle_of_repose_deg, r.heap.slope_fit_angle_deg, r.heap.apex_height,
                r.heap.base_radii[0], r.heap.base_radii[1], r.heap.base_radii[2], r.heap.base_radii[3],
                r.static_reached ? "yes" : "no");
  } else {
    std::printf("%sno heap: %s\n", prefix, r.heap.reason.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string shape = "sphere";
  long threads = 1, seed = 1, lift_speed_mm_s = 10, runs = 1;
  if (!bench::parse_flags(argc, argv,
                          {{"--shape", nullptr, &shape}, {"--threads", &threads}, {"--seed", &seed},
                           {"--lift-speed-mm-s", &lift_speed_mm_s}, {"--runs", &runs}})) {
    return 2;
  }
  std::printf("repose benchmark: full-size test, shape %s, %ld run(s) at once of %ld thread(s), seed %ld, lift %ld mm/s\n",
              shape.c_str(), runs, threads, seed, lift_speed_mm_s);
  std::fflush(stdout);
  std::vector<Run> all(static_cast<std::size_t>(runs));
  const auto start = std::chrono::steady_clock::now();
  {
    std::vector<std::thread> started;
    for (long k = 0; k < runs; ++k) {
      Run& run = all[static_cast<std::size_t>(k)];
      run.seed = seed + k;
      const nlohmann::json config = {{"shape", shape},
                                     {"threads", threads},
                                     {"seed", run.seed},
                                     {"cylinder", {{"lift_speed", lift_speed_mm_s / 1000.0}}}};
      started.emplace_back([config, &run] { run_test(config, run); });
    }
    for (std::thread& t : started) t.join();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double sphere_steps = 0.0;
  bool failed = false;
  for (const Run& run : all) {
    const std::string prefix = runs > 1 ? "seed " + std::to_string(run.seed) + ": " : "";
    print_run(run, prefix.c_str());
    sphere_steps += run.result.sphere_steps;
    failed = failed || !run.error.empty();
  }
  if (runs > 1) {
    std::printf("%ld runs together: wall time %.1f s (%.1f min), %.2f M sphere-steps/s in all\n", runs, wall,
                wall / 60.0, sphere_steps / wall / 1e6);
  }
  return failed ? 1 : 0;
}

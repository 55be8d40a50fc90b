// Repose benchmark: the full-size injection test (250 x 900 mm cylinder, special-grade ballast, lifted at
// 10 mm/s, E = 5.45e8 Pa) at the paper's optimum (e 0.72, mu_s 0.56, mu_r 0.27), from the same defaults as
// `ballast repose`. Prints wall time, sphere-steps per second and the angle.
//
//   ballast_bench_repose [--shape sphere|ballast_blocky|...] [--threads N] [--seed N] [--lift-speed-mm-s N]
//
// The peer: LIGGGHTS 3.8 on this machine runs a 916-sphere column in a lifted 250 mm mesh tube
// (E = 5.45e8 Pa, dt = 3e-5 s, 10 mm/s) at about 2.4 M sphere-steps/s on one core.
#include <chrono>
#include <cstdio>
#include <string>

#include "bench/bench_scene.hpp"
#include "engine/repose_test.hpp"
#include "scene/repose_config.hpp"

using namespace ballast;

int main(int argc, char** argv) {
  std::string shape = "sphere";
  long threads = 1, seed = 1, lift_speed_mm_s = 10;
  if (!bench::parse_flags(argc, argv,
                          {{"--shape", nullptr, &shape}, {"--threads", &threads}, {"--seed", &seed},
                           {"--lift-speed-mm-s", &lift_speed_mm_s}})) {
    return 2;
  }
  const nlohmann::json config = {{"shape", shape},
                                 {"threads", threads},
                                 {"seed", seed},
                                 {"cylinder", {{"lift_speed", lift_speed_mm_s / 1000.0}}}};
  const scene::ReposeConfig parsed = scene::parse_repose_config(config, ".");
  std::printf("repose benchmark: full-size test, shape %s, %ld thread(s), seed %ld, lift %ld mm/s\n", shape.c_str(),
              threads, seed, lift_speed_mm_s);
  std::fflush(stdout);
  // Wall time and sphere-steps per phase, from the test's progress reports, to show where the time goes.
  struct PhaseTally {
    double seconds = 0.0, sphere_steps = 0.0;
  };
  PhaseTally phases[3];
  auto last_wall = std::chrono::steady_clock::now();
  std::uint64_t last_steps = 0;
  const engine::ReposeResult r = engine::run_repose_test(parsed.test, [&](engine::ReposePhase phase, const engine::Simulation& sim) {
    const auto now = std::chrono::steady_clock::now();
    std::size_t active = 0;
    for (std::uint8_t a : sim.spheres().active) active += a;
    PhaseTally& t = phases[static_cast<int>(phase)];
    t.seconds += std::chrono::duration<double>(now - last_wall).count();
    t.sphere_steps += static_cast<double>(sim.steps() - last_steps) * static_cast<double>(active);
    last_wall = now;
    last_steps = sim.steps();
  });
  std::printf("particles %zu (%zu spheres), mass %.2f kg, time step %.3g s, %llu steps, %.2f s simulated\n",
              r.body_count, r.sphere_count, r.mass, r.time_step, static_cast<unsigned long long>(r.steps),
              r.simulated_time);
  std::printf("wall time %.1f s  (%.1f min), %.2f M sphere-steps/s\n", r.wall_time, r.wall_time / 60.0,
              r.sphere_steps / r.wall_time / 1e6);
  for (engine::ReposePhase phase : {engine::ReposePhase::Fill, engine::ReposePhase::Lift, engine::ReposePhase::Settle}) {
    const PhaseTally& t = phases[static_cast<int>(phase)];
    std::printf("  %-6s %7.1f s wall, %6.2f M sphere-steps/s\n", engine::phase_name(phase), t.seconds,
                t.seconds > 0.0 ? t.sphere_steps / t.seconds / 1e6 : 0.0);
  }
  if (r.heap.heap) {
    std::printf("angle of repose %.2f deg (slope fit %.2f deg), H %.3f m, L %.3f %.3f %.3f %.3f m, static %s\n",
                r.heap.angle_of_repose_deg, r.heap.slope_fit_angle_deg, r.heap.apex_height, r.heap.base_radii[0],
                r.heap.base_radii[1], r.heap.base_radii[2], r.heap.base_radii[3], r.static_reached ? "yes" : "no");
  } else {
    std::printf("no heap: %s\n", r.heap.reason.c_str());
  }
  return 0;
}

// Stiffness study: how much the repose angle moves when Young's modulus goes from the reduced 5.45e8 Pa to
// the paper's 5.45e10 Pa, on the scaled heap of the test suite (a 100 x 100 mm cylinder of 17-22 mm
// particles lifted at 0.1 m/s), for spheres and four-sphere blocky clumps, three seeds each. The time step
// follows the modulus (0.2 Rayleigh times, dt ~ E^-1/2), so the 5.45e10 runs take ten times the steps.
//
//   ballast_bench_stiffness [--seeds N] [--threads N]
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench_scene.hpp"
#include "engine/repose_test.hpp"
#include "scene/repose_config.hpp"

using namespace ballast;

int main(int argc, char** argv) {
  long seeds = 3, threads = 1;
  if (!bench::parse_flags(argc, argv, {{"--seeds", &seeds}, {"--threads", &threads}})) return 2;
  std::printf("stiffness study: scaled repose heap (100 x 100 mm cylinder, 17-22 mm, lift 0.1 m/s), paper "
              "optimum e 0.72 mu_s 0.56 mu_r 0.27, seeds 1..%ld\n",
              seeds);
  std::printf("%-22s %10s %10s %8s  %-28s %8s %8s %9s\n", "shape", "E (Pa)", "dt (s)", "bodies", "angles (deg)",
              "mean", "sd", "wall (s)");
  for (const std::string shape : {"sphere", "blocky-4"}) {
    for (double modulus : {5.45e8, 5.45e9, 5.45e10}) {
      std::vector<double> angles;
      double wall = 0.0, dt = 0.0;
      std::size_t bodies = 0;
      for (long seed = 1; seed <= seeds; ++seed) {
        nlohmann::json config = {
            {"cylinder", {{"diameter", 0.1}, {"height", 0.1}, {"lift_speed", 0.1}}},
            {"grading", {{"sieve_sizes", {0.017, 0.022}}, {"passing_pct", {0, 100}}}},
            {"youngs_modulus", modulus},
            {"static_kinetic_energy", 1e-4},
            {"max_settle_time", 5.0},
            {"seed", seed},
            {"threads", threads}};
        config["shape"] = shape == "sphere" ? nlohmann::json("sphere")
                                            : nlohmann::json{{"builtin", "ballast_blocky"}, {"spheres", 4}};
        const scene::ReposeConfig parsed = scene::parse_repose_config(config, ".");
        const engine::ReposeResult r = engine::run_repose_test(parsed.test);
        angles.push_back(r.heap.angle_of_repose_deg);
        wall += r.wall_time;
        dt = r.time_step;
        bodies = r.body_count;
      }
      double mean = 0.0, sd = 0.0;
      for (double a : angles) mean += a / static_cast<double>(angles.size());
      for (double a : angles) sd += (a - mean) * (a - mean) / std::max<double>(1.0, static_cast<double>(angles.size()) - 1.0);
      sd = std::sqrt(sd);
      std::string list;
      for (double a : angles) {
        char text[16];
        std::snprintf(text, sizeof text, "%.2f ", a);
        list += text;
      }
      std::printf("%-22s %10.3g %10.3g %8zu  %-28s %8.2f %8.2f %9.1f\n", shape.c_str(), modulus, dt, bodies,
                  list.c_str(), mean, sd, wall);
      std::fflush(stdout);
    }
  }
  return 0;
}

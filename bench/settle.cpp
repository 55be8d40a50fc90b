// Settling benchmark: a fixed random pack of polydisperse spheres (Hertz-Mindlin with rolling friction)
// falls into a box for a fixed number of steps. Prints sphere-steps per second and contacts per sphere for
// 1 and 2 threads, with the box made of planes and again of triangle meshes (wall contacts must cost no
// more than particle contacts), and with the box periodic along y instead of walled there (the periodic
// images must cost the pair loop next to nothing).
//
//   ballast_bench_settle [--spheres N] [--steps N] [--warmup N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_scene.hpp"
#include "engine/simulation.hpp"

using namespace ballast::engine;
using namespace ballast::bench;

namespace {

struct Options {
  long spheres = 20000;
  long steps = 2000;
  long warmup = 200;
};

constexpr double kHalfWidth = 1.2;
constexpr double kHeight = 3.0;

// The fixed random pack: spheres with radii of the special-grade band (sieve sizes 22.4-63 mm) on a
// jittered lattice, fixed by the seed, then settled (untimed) under gravity with strong damping into a
// resting bed, so the timed steps see the contacts of a real heap rather than free flight.
ParticleArrays prepare_pack(const Options& o) {
  Scene s = base_scene();
  s.interactions[0].restitution = s.interactions[1].restitution = 0.2;
  add_box(s, kHalfWidth, kHeight, false);
  const double r_min = 0.0112, r_max = 0.0315;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double spacing = 2.0 * r_max * 1.02;
  const int per_row = static_cast<int>(2.0 * (kHalfWidth - r_max) / spacing);
  for (long k = 0; k < o.spheres; ++k) {
    const int layer = static_cast<int>(k / (per_row * per_row));
    const int in_layer = static_cast<int>(k % (per_row * per_row));
    ParticleSpec p;
    p.radius = r_min + (r_max - r_min) * unit(rng);
    const double slack = 0.5 * (spacing - 2.0 * p.radius);
    p.position = Vec3(-kHalfWidth + r_max + spacing * (in_layer % per_row) + 0.5 * spacing,
                      -kHalfWidth + r_max + spacing * (in_layer / per_row) + 0.5 * spacing,
                      r_max + spacing * (layer + 0.5));
    p.position += Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 2.0 * slack;
    s.particles.push_back(p);
  }
  s.threads = 2;
  Simulation sim(s);
  const auto start = std::chrono::steady_clock::now();
  const double fall_time = std::sqrt(2.0 * s.particles.back().position.z() / 9.81);
  sim.advance_to(fall_time + 0.3);
  std::printf("prepared the pack in %.1f s (%.2f s simulated, %llu steps): kinetic energy %.3g J, "
              "contacts/sphere %.2f\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), sim.time(),
              static_cast<unsigned long long>(sim.steps()), sim.kinetic_energy(),
              static_cast<double>(sim.contact_count()) / static_cast<double>(o.spheres));
  return sim.particles();
}

enum class Box { Planes, Meshes, PeriodicY };

void measure(const Options& o, const ParticleArrays& pack, Box box) {
  double single_rate = 0.0;
  for (int threads : {1, 2}) {
    Scene scene = base_scene();
    add_box(scene, kHalfWidth, kHeight, box == Box::Meshes);
    if (box == Box::PeriodicY) {
      scene.walls.resize(3);  // the floor and the x walls; y repeats every 2 kHalfWidth
      scene.domain.periodic_axis = 1;
      scene.domain.min.y() = -kHalfWidth;
      scene.domain.max.y() = kHalfWidth;
    }
    for (std::size_t i = 0; i < pack.size(); ++i) {
      ParticleSpec p;
      p.radius = pack.radius[i];
      p.position = pack.position[i];
      p.velocity = pack.velocity[i];
      p.angular_velocity = pack.angular_velocity[i];
      scene.particles.push_back(p);
    }
    scene.threads = threads;
    Simulation sim(scene);
    for (int k = 0; k < o.warmup; ++k) sim.step();
    const auto rebuilds_before = sim.neighbor_rebuilds();
    const auto start = std::chrono::steady_clock::now();
    sim.advance_steps(static_cast<std::uint64_t>(o.steps));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = static_cast<double>(pack.size()) * o.steps / seconds;
    if (threads == 1) single_rate = rate;
    std::printf("%-5s walls  threads %d  %7.2f s  %6.2f M sphere-steps/s  contacts/sphere %.2f  candidate pairs/sphere "
                "%.2f  steps/rebuild %.0f  speed-up %.2f\n",
                box == Box::Meshes ? "mesh" : box == Box::Planes ? "plane" : "per-y", threads, seconds, rate / 1e6,
                static_cast<double>(sim.contact_count()) / static_cast<double>(pack.size()),
                static_cast<double>(sim.candidate_pairs()) / static_cast<double>(pack.size()),
                o.steps / static_cast<double>(std::max<std::uint64_t>(1, sim.neighbor_rebuilds() - rebuilds_before)),
                rate / single_rate);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_flags(argc, argv, {{"--spheres", &o.spheres}, {"--steps", &o.steps}, {"--warmup", &o.warmup}})) return 2;
  std::printf("settle benchmark: %ld spheres, %ld warm-up + %ld timed steps, Hertz-Mindlin + CDT rolling friction\n",
              o.spheres, o.warmup, o.steps);
  const ParticleArrays pack = prepare_pack(o);
  measure(o, pack, Box::Planes);
  measure(o, pack, Box::Meshes);
  measure(o, pack, Box::PeriodicY);
  return 0;
}

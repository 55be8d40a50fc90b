// Clump benchmark: 5,000 clumps of a built-in ballast shape (default "ballast_blocky", 20 spheres each),
// graded by the special-grade curve, randomly oriented on a jittered lattice with random velocities, fall
// and collide in a box. Prints body-steps and sphere-steps per second, contacts per sphere and the cost of
// a sphere-step (compare with ballast_bench_settle's lone spheres) for 1 and 2 threads.
//
//   ballast_bench_settle_clumps [--clumps N] [--steps N] [--warmup N] [--template NAME] [--spheres-per-clump N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "bench/bench_scene.hpp"
#include "engine/ballast_shapes.hpp"
#include "engine/grading.hpp"
#include "engine/simulation.hpp"

using namespace ballast::engine;
using namespace ballast::bench;

namespace {

struct Options {
  long clumps = 5000;
  long steps = 300;
  long warmup = 100;
  std::string shape = "ballast_blocky";
  long spheres_per_clump = 20;
};

Scene clump_scene(const Options& o, int threads) {
  Scene s = base_scene();
  const FilledShape shape = builtin_shape(o.shape, ShapeFillSettings{static_cast<int>(o.spheres_per_clump)});
  s.templates = {shape.clump};
  const double density = s.materials[0].density;
  const std::vector<double> sizes =
      sample_sizes(special_grade_ballast(), o.clumps, density * shape.clump_volume, s.seed);
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double largest = 0.0;
  for (double size : sizes) largest = std::max(largest, size);
  // Bounding diameter of the largest clump: the shape's longest extent scaled to the largest sieve size.
  const double spacing = 1.0 * largest * shape.principal_dimensions.x() / shape.sieve_size;
  // A cubic block of clumps in a box just wider than it.
  const int per_row = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(o.clumps))));
  const double half_width = 0.5 * spacing * (per_row + 1);
  for (long k = 0; k < o.clumps; ++k) {
    const int layer = static_cast<int>(k / (per_row * per_row));
    const int in_layer = static_cast<int>(k % (per_row * per_row));
    ParticleSpec p;
    p.clump_template = 0;
    p.scale = sizes[k] / shape.sieve_size;
    p.position = Vec3(-half_width + spacing * (in_layer % per_row + 1), -half_width + spacing * (in_layer / per_row + 1),
                      spacing * (layer + 0.6));
    p.orientation = Eigen::Quaterniond(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized();
    p.velocity = Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    // A uniform compression of the block toward its centre (neighbours close at 8 spacings per second,
    // about 0.6 m/s), so the lattice turns into a contacting pack within a few thousand steps.
    p.velocity -= 8.0 * (p.position - Vec3(0, 0, 0.5 * spacing * per_row));
    s.particles.push_back(p);
  }
  add_box(s, half_width, s.particles.back().position.z() + spacing, false);
  s.threads = threads;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_flags(argc, argv,
                   {{"--clumps", &o.clumps}, {"--steps", &o.steps}, {"--warmup", &o.warmup},
                    {"--template", nullptr, &o.shape}, {"--spheres-per-clump", &o.spheres_per_clump}})) {
    return 2;
  }
  double single = 0.0;
  for (int threads : {1, 2}) {
    Simulation sim(clump_scene(o, threads));
    const double spheres = static_cast<double>(sim.spheres().size());
    if (threads == 1) {
      std::printf("clump benchmark: %ld clumps of %s (%.0f spheres in all), time step %.3g s; warm-up until in "
                  "contact, then %ld + %ld timed steps\n",
                  o.clumps, o.shape.c_str(), spheres, sim.time_step(), o.warmup, o.steps);
    }
    // Warm up until the pack is in contact (a third of a contact per sphere), then the fixed extra steps.
    while (static_cast<double>(sim.contact_count()) < spheres / 3.0 && sim.steps() < 20000) {
      for (int k = 0; k < 100; ++k) sim.step();
    }
    for (int k = 0; k < o.warmup; ++k) sim.step();
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < o.steps; ++k) sim.step();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double body_rate = static_cast<double>(o.clumps) * o.steps / seconds;
    const double sphere_rate = spheres * o.steps / seconds;
    if (threads == 1) single = sphere_rate;
    if (static_cast<double>(sim.contact_count()) < spheres / 3.0) {
      std::printf("warning: the pack reached only %.2f contacts per sphere: these are mostly free-flight figures, "
                  "not a settling pack's\n",
                  static_cast<double>(sim.contact_count()) / spheres);
    }
    std::printf("threads %d  (after %llu steps)  %7.2f s  %6.3f M body-steps/s  %6.2f M sphere-steps/s  %5.0f ns/sphere-step  "
                "contacts/sphere %.2f  speed-up %.2f\n",
                threads, static_cast<unsigned long long>(sim.steps()), seconds, body_rate / 1e6, sphere_rate / 1e6, 1e9 / sphere_rate,
                static_cast<double>(sim.contact_count()) / spheres, sphere_rate / single);
  }
  return 0;
}

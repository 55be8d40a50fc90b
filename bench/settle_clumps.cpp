// Clump benchmark: a settled pack of 5,000 clumps of the default repose template ("ballast_blocky", 10
// spheres each, none under 0.7 of the largest) graded by the special-grade curve, in a box. The pack is prepared once (clumps on a lattice
// fall under gravity with strong damping until they rest on each other) and cached to a file, since that
// takes minutes; the timed steps then continue it with the paper's optimum parameters. Prints body-steps
// and sphere-steps per second, contacts per sphere, and the cost of a sphere-step (compare with
// ballast_bench_settle's lone spheres) for 1 and 2 threads.
//
//   ballast_bench_settle_clumps [--clumps N] [--steps N] [--warmup N] [--template NAME]
//                               [--spheres-per-clump N] [--cache FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "bench/bench_scene.hpp"
#include "engine/ballast_shapes.hpp"
#include "engine/clump_template.hpp"
#include "engine/grading.hpp"
#include "engine/simulation.hpp"

using namespace ballast::engine;
using namespace ballast::bench;

namespace {

struct Options {
  long clumps = 5000;
  long steps = 500;
  long warmup = 50;
  std::string shape = "ballast_blocky";
  long spheres_per_clump = 10;
  std::string cache = "clump-pack.bin";
};

constexpr double kHalfWidth = 1.0;  // m: the box is 2 m x 2 m, so the pack is about 0.5 m deep

/// The state of a prepared pack: one record per clump.
struct PackedClump {
  double scale;
  double position[3];
  double orientation[4];  // w, x, y, z of the template frame
};

Scene empty_scene(const FilledShape& shape, int threads) {
  Scene s = base_scene();
  s.templates = {shape.clump};
  add_box(s, kHalfWidth, 3.0, false);
  s.threads = threads;
  return s;
}

ParticleSpec clump_spec(const PackedClump& c) {
  ParticleSpec p;
  p.clump_template = 0;
  p.scale = c.scale;
  p.position = Vec3(c.position[0], c.position[1], c.position[2]);
  p.orientation = Eigen::Quaterniond(c.orientation[0], c.orientation[1], c.orientation[2], c.orientation[3]);
  return p;
}

std::string cache_key(const Options& o) {
  return "ballast clump pack v3 " + o.shape + " " + std::to_string(o.spheres_per_clump) + " " +
         std::to_string(o.clumps) + "\n";
}

bool load_pack(const Options& o, std::vector<PackedClump>& pack) {
  std::ifstream in(o.cache, std::ios::binary);
  if (!in) return false;
  std::string key;
  std::getline(in, key);
  if (key + "\n" != cache_key(o)) return false;
  pack.resize(static_cast<std::size_t>(o.clumps));
  in.read(reinterpret_cast<char*>(pack.data()), static_cast<std::streamsize>(pack.size() * sizeof(PackedClump)));
  return static_cast<bool>(in);
}

// Graded clumps on a jittered lattice in the box, each in a cell as wide as the largest clump's bounding
// sphere and randomly oriented, fall onto the floor and each other with restitution 0.2 until the last layer
// has landed and rested for 0.3 s.
std::vector<PackedClump> prepare_pack(const Options& o, const FilledShape& shape) {
  Scene s = empty_scene(shape, 2);
  s.interactions[0].restitution = s.interactions[1].restitution = 0.2;
  const double density = s.materials[0].density;
  const std::vector<double> sizes =
      sample_sizes(special_grade_ballast(), static_cast<std::size_t>(o.clumps), density * shape.clump_volume, s.seed);
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double largest = 0.0;
  for (double size : sizes) largest = std::max(largest, size);
  // Bounding radius about the centre of mass (which is where a particle's position puts the clump).
  const Vec3 centre = union_mass_properties(shape.clump.spheres).centre_of_mass;
  double bound = 0.0;
  for (const TemplateSphere& t : shape.clump.spheres) bound = std::max(bound, (t.centre - centre).norm() + t.radius);
  const double spacing = 2.0 * bound * largest / shape.sieve_size * 1.02;
  const int per_row = static_cast<int>(2.0 * kHalfWidth / spacing);
  for (long k = 0; k < o.clumps; ++k) {
    const int layer = static_cast<int>(k / (per_row * per_row)), in_layer = static_cast<int>(k % (per_row * per_row));
    ParticleSpec p;
    p.clump_template = 0;
    p.scale = sizes[static_cast<std::size_t>(k)] / shape.sieve_size;
    p.position = Vec3(-kHalfWidth + spacing * (in_layer % per_row + 0.5), -kHalfWidth + spacing * (in_layer / per_row + 0.5),
                      spacing * (layer + 0.5));
    p.orientation = Eigen::Quaterniond(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized();
    s.particles.push_back(p);
  }
  const auto start = std::chrono::steady_clock::now();
  Simulation sim(s);
  // Until the last layer has landed, then until the pack rests: kinetic energy under 1e-3 J/kg (a speed
  // of about 4.5 cm/s), or a second more at most.
  const double fall_time = std::sqrt(2.0 * s.particles.back().position.z() / 9.81);
  double mass = 0.0;
  for (double m : sim.particles().mass) mass += m;
  while (sim.time() < fall_time + 0.3 || (sim.kinetic_energy() / mass > 1e-3 && sim.time() < fall_time + 1.3)) {
    sim.advance_to(sim.time() + 0.05);
    std::fprintf(stderr, "preparing the pack: t = %.2f s (landed by %.2f s), %.2f contacts per sphere, %.3g J/kg\n",
                 sim.time(), fall_time, static_cast<double>(sim.contact_count()) / static_cast<double>(sim.spheres().size()),
                 sim.kinetic_energy() / mass);
  }
  std::printf("prepared the pack in %.0f s (%.2f s simulated, %llu steps), kinetic energy %.3g J\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), sim.time(),
              static_cast<unsigned long long>(sim.steps()), sim.kinetic_energy());
  std::vector<PackedClump> pack;
  const ParticleArrays& b = sim.particles();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!b.active[i]) continue;
    const Eigen::Quaterniond q = b.template_orientation(i);
    pack.push_back({b.scale[i], {b.position[i].x(), b.position[i].y(), b.position[i].z()}, {q.w(), q.x(), q.y(), q.z()}});
  }
  std::ofstream out(o.cache, std::ios::binary);
  out << cache_key(o);
  out.write(reinterpret_cast<const char*>(pack.data()), static_cast<std::streamsize>(pack.size() * sizeof(PackedClump)));
  if (!out) std::fprintf(stderr, "warning: could not write the pack cache %s\n", o.cache.c_str());
  return pack;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_flags(argc, argv,
                   {{"--clumps", &o.clumps}, {"--steps", &o.steps}, {"--warmup", &o.warmup},
                    {"--template", nullptr, &o.shape}, {"--spheres-per-clump", &o.spheres_per_clump},
                    {"--cache", nullptr, &o.cache}})) {
    return 2;
  }
  // The repose test's default fill of a stone: no sphere under 0.7 of the largest that fits.
  ShapeFillSettings fill{static_cast<int>(o.spheres_per_clump)};
  fill.min_radius_ratio = 0.7;
  const FilledShape shape = builtin_shape(o.shape, fill);
  std::vector<PackedClump> pack;
  if (load_pack(o, pack)) {
    std::printf("clump pack read from %s\n", o.cache.c_str());
  } else {
    pack = prepare_pack(o, shape);
  }
  double single = 0.0;
  for (int threads : {1, 2}) {
    Scene s = empty_scene(shape, threads);
    for (const PackedClump& c : pack) s.particles.push_back(clump_spec(c));
    Simulation sim(s);
    const double spheres = static_cast<double>(sim.spheres().size());
    const double bodies = static_cast<double>(pack.size());
    if (threads == 1) {
      std::printf("clump benchmark: %.0f clumps of %s (%.0f spheres), time step %.3g s, %ld warm-up + %ld timed "
                  "steps\n",
                  bodies, o.shape.c_str(), spheres, sim.time_step(), o.warmup, o.steps);
    }
    for (long k = 0; k < o.warmup; ++k) sim.step();
    const auto start = std::chrono::steady_clock::now();
    sim.advance_steps(static_cast<std::uint64_t>(o.steps));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double body_rate = bodies * static_cast<double>(o.steps) / seconds;
    const double sphere_rate = spheres * static_cast<double>(o.steps) / seconds;
    if (threads == 1) single = sphere_rate;
    std::printf("threads %d  %7.2f s  %6.3f M body-steps/s  %6.2f M sphere-steps/s  %5.0f ns/sphere-step  "
                "contacts/sphere %.2f  speed-up %.2f\n",
                threads, seconds, body_rate / 1e6, sphere_rate / 1e6, 1e9 / sphere_rate,
                static_cast<double>(sim.contact_count()) / spheres, sphere_rate / single);
  }
  return 0;
}

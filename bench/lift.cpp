// Lift benchmark: the time steps of the repose test's lift phase alone, so a change to the step can be
// timed in seconds rather than the full test's minutes. The full-size cylinder (250 x 900 mm, the paper's
// optimum, E = 5.45e8 Pa) is rain-filled and struck off once, as ballast_bench_repose does, and the filled
// state (positions, orientations, velocities) is cached to a file; the timed run then lifts the cylinder at
// 10 mm/s from that state for a fixed number of steps. Contact histories are not cached, so the first steps
// re-form them; warm-up steps are left out of the figures.
//
//   ballast_bench_lift [--shape sphere|ballast_blocky|...] [--threads N] [--steps N] [--warmup N]
//                      [--seed N] [--cache FILE] [--share-from N] [--save-after FILE] [--order spatial|listed]
//
// --share-from sets the smallest loop (spheres or pairs) that is shared among threads (Scene::min_items_to_share),
// for the fill and the timed steps alike; a fill (no cache yet) prints its own wall time. --save-after writes
// the state after the warm-up to FILE, which --cache then reads like the fill: a way to time a later stretch of
// the lift (a spreading heap) without its warm-up. --order listed keeps the bodies in the order they were
// filled instead of the engine's spatial order (Scene::neighbor.spatial_order), for comparison.
//
// Prints sphere-steps per second and a fingerprint of the final state (the centre of mass and the kinetic
// energy), which changes when a change to the step changes the results.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "bench/bench_scene.hpp"
#include "engine/rain_fill.hpp"
#include "engine/repose_test.hpp"
#include "engine/simulation.hpp"
#include "engine/thread_pool.hpp"
#include "scene/repose_config.hpp"

using namespace ballast;
using namespace ballast::engine;

namespace {

/// One body of the filled state.
struct FilledBody {
  double scale, radius;
  double position[3], orientation[4], velocity[3], angular_velocity[3];
};

std::string cache_key(const std::string& shape, long seed) {
  return "ballast filled cylinder v1 " + shape + " seed " + std::to_string(seed);
}

// A state whose key starts with `key`: the fill itself, or a later state of the same fill (--save-after).
// A later state records how far the cylinder had been lifted (m) at the end of its key.
bool load_filled(const std::string& path, const std::string& key, std::vector<FilledBody>& out, double& lifted) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line) || line.rfind(key, 0) != 0) return false;
  const std::size_t at = line.find("cylinder lifted ");
  lifted = at == std::string::npos ? 0.0 : std::stod(line.substr(at + 16));
  std::size_t count = 0;
  in.read(reinterpret_cast<char*>(&count), sizeof count);
  out.resize(count);
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(count * sizeof(FilledBody)));
  return static_cast<bool>(in);
}

// Fills the cylinder and strikes off the excess exactly as run_repose_test does, and keeps what is left.
FilledBody body_state(const ParticleArrays& b, std::size_t i) {
  const Vec3& x = b.position[i];
  const Eigen::Quaterniond q = b.template_orientation(i);
  return {b.scale[i], b.radius[i], {x.x(), x.y(), x.z()}, {q.w(), q.x(), q.y(), q.z()},
          {b.velocity[i].x(), b.velocity[i].y(), b.velocity[i].z()},
          {b.angular_velocity[i].x(), b.angular_velocity[i].y(), b.angular_velocity[i].z()}};
}

void save_state(const std::string& path, const std::string& key, const std::vector<FilledBody>& bodies) {
  std::ofstream out(path, std::ios::binary);
  const std::size_t count = bodies.size();
  out << key << "\n";
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  out.write(reinterpret_cast<const char*>(bodies.data()), static_cast<std::streamsize>(count * sizeof(FilledBody)));
  if (!out) std::fprintf(stderr, "warning: could not write the state file %s\n", path.c_str());
}

std::vector<FilledBody> fill_cylinder(const ReposeTest& test, std::size_t share_from) {
  Scene scene = repose_scene(test);
  scene.min_items_to_share = share_from;
  Simulation sim(scene);
  rain_fill(sim, scene, *scene.fill, [](const Simulation& s) {
    std::fprintf(stderr, "filling: t = %.2f s, %zu bodies\n", s.time(), s.particles().size());
  });
  const ParticleArrays& b = sim.particles();
  std::vector<std::uint8_t> kept(b.active.begin(), b.active.end());
  for (std::uint32_t i : struck_off_bodies(b, test)) kept[i] = 0;
  std::vector<FilledBody> out;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (kept[i]) out.push_back(body_state(b, i));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string shape = "sphere", cache = "filled-cylinder.bin", save_after;
  long threads = 1, seed = 1, steps = 40000, warmup = 2000;
  long share_from = static_cast<long>(ThreadPool::kDefaultMinItemsToShare);
  std::string order = "spatial";
  if (!bench::parse_flags(argc, argv,
                          {{"--shape", nullptr, &shape}, {"--threads", &threads}, {"--seed", &seed},
                           {"--steps", &steps}, {"--warmup", &warmup}, {"--cache", nullptr, &cache},
                           {"--share-from", &share_from}, {"--save-after", nullptr, &save_after},
                           {"--order", nullptr, &order}})) {
    return 2;
  }
  if (order != "spatial" && order != "listed") {
    std::fprintf(stderr, "--order must be 'spatial' or 'listed', not '%s'\n", order.c_str());
    return 2;
  }
  const scene::ReposeConfig parsed = scene::parse_repose_config({{"shape", shape}, {"seed", seed}}, ".");
  ReposeTest test = parsed.test;
  test.threads = static_cast<int>(threads);
  const std::string key = cache_key(shape, seed);
  std::vector<FilledBody> filled;
  double lifted = 0.0;  // m, of a state saved with --save-after
  if (load_filled(cache, key, filled, lifted)) {
    std::printf("filled state read from %s\n", cache.c_str());
  } else {
    const auto start = std::chrono::steady_clock::now();
    filled = fill_cylinder(test, static_cast<std::size_t>(share_from));
    std::printf("filled the cylinder in %.1f s on %d thread(s)\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), test.threads);
    save_state(cache, key, filled);
  }

  Scene scene = repose_scene(test);
  const FillSpec fill = *scene.fill;
  scene.fill.reset();
  scene.threads = test.threads;
  scene.min_items_to_share = static_cast<std::size_t>(share_from);
  scene.neighbor.spatial_order = order == "spatial";
  for (const FilledBody& f : filled) {
    ParticleSpec p;
    p.material = fill.material;
    p.clump_template = fill.clump_template;
    p.scale = f.scale;
    p.radius = f.radius;
    p.position = Vec3(f.position[0], f.position[1], f.position[2]);
    p.orientation = Eigen::Quaterniond(f.orientation[0], f.orientation[1], f.orientation[2], f.orientation[3]);
    p.velocity = Vec3(f.velocity[0], f.velocity[1], f.velocity[2]);
    p.angular_velocity = Vec3(f.angular_velocity[0], f.angular_velocity[1], f.angular_velocity[2]);
    scene.particles.push_back(p);
  }
  scene.walls[kReposeCylinderWall].velocity = Vec3(0, 0, test.lift_speed);
  std::get<CylinderShape>(scene.walls[kReposeCylinderWall].shape).base.z() += lifted;
  Simulation sim(scene);
  for (long k = 0; k < warmup; ++k) sim.step();
  if (!save_after.empty()) {
    // Keep the state after the warm-up and where the cylinder was, so a run from it goes on lifting from there.
    std::vector<FilledBody> later;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
      if (sim.particles().active[i]) later.push_back(body_state(sim.particles(), i));
    }
    char where[64];
    std::snprintf(where, sizeof where, "%.17g", lifted + sim.wall_displacement(kReposeCylinderWall).z());
    save_state(save_after, key + " after " + std::to_string(warmup) + " lift steps, cylinder lifted " + where, later);
    std::printf("state after %ld lift steps written to %s\n", warmup, save_after.c_str());
  }
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t rebuilds_before = sim.neighbor_rebuilds();
  sim.advance_steps(static_cast<std::uint64_t>(steps));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double sphere_steps = static_cast<double>(sim.spheres().size()) * static_cast<double>(steps);

  Vec3 centre = Vec3::Zero();
  double mass = 0.0;
  const ParticleArrays& b = sim.particles();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!b.active[i]) continue;
    centre += b.mass[i] * b.position[i];
    mass += b.mass[i];
  }
  centre /= mass;
  std::printf("lift benchmark: shape %s, %ld thread(s), %zu bodies (%zu spheres), dt %.3g s, %ld steps after %ld\n",
              shape.c_str(), threads, b.size(), sim.spheres().size(), sim.time_step(), steps, warmup);
  std::printf("%.2f s: %.2f M sphere-steps/s, %.1f us per step, %.2f contacts per sphere, %.2f candidate pairs per "
              "sphere, %llu rebuilds\n",
              seconds, sphere_steps / seconds / 1e6, seconds / static_cast<double>(steps) * 1e6,
              static_cast<double>(sim.contact_count()) / static_cast<double>(sim.spheres().size()),
              static_cast<double>(sim.candidate_pairs()) / static_cast<double>(sim.spheres().size()),
              static_cast<unsigned long long>(sim.neighbor_rebuilds() - rebuilds_before));
  std::printf("fingerprint: centre of mass (%.17g, %.17g, %.17g) m, kinetic energy %.17g J\n", centre.x(), centre.y(),
              centre.z(), sim.kinetic_energy());
  return 0;
}

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/rain_fill.hpp"
#include "engine/simulation.hpp"

namespace ballast::engine {

ParticleSnapshot take_snapshot(const Simulation& sim, std::string label) {
  ParticleSnapshot snapshot{std::move(label), sim.time(), sim.particles(), {}, {}, {}};
  for (std::size_t w = 0; w < sim.wall_loads().size(); ++w) {
    snapshot.wall_displacements.push_back(sim.wall_displacement(w));
    snapshot.wall_turns.push_back(sim.wall_turn(w));
    snapshot.wall_turn_centres.push_back(sim.wall_turn_centre(w));
  }
  return snapshot;
}

RunResult run_scene(const Scene& scene_file, const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  Scene scene = scene_file;
  if (scene.fill) prepare_fill_scene(scene, *scene.fill);
  Simulation sim(scene);
  RunResult result;
  if (scene.fill) result.fill = rain_fill(sim, scene, *scene.fill, progress);
  result.time_step = sim.time_step();
  result.warnings = sim.warnings();
  result.wall_loads.resize(scene.walls.size());
  auto sample = [&] {
    result.kinetic_energy_time.push_back(sim.time());
    result.kinetic_energy.push_back(sim.kinetic_energy());
    for (std::size_t w = 0; w < scene.walls.size(); ++w) {
      result.wall_loads[w].time.push_back(sim.time());
      result.wall_loads[w].force.push_back(sim.wall_loads()[w].force);
      result.wall_loads[w].torque.push_back(sim.wall_loads()[w].torque);
      result.wall_loads[w].displacement.push_back(sim.wall_displacement(w));
    }
    if (progress) progress(sim);
  };
  // The timed run starts where the fill (if any) ended and lasts `duration`.
  const std::uint64_t first_step = sim.steps();
  const auto total_steps =
      first_step + static_cast<std::uint64_t>(std::ceil(scene.time.duration / sim.time_step() - 1e-9));
  const auto output_every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(scene.time.output_interval / sim.time_step())));
  sample();
  while (sim.steps() < total_steps) {
    // Up to the next sample, or the end.
    const std::uint64_t done = sim.steps() - first_step;
    sim.advance_steps(std::min(output_every - done % output_every, total_steps - sim.steps()));
    sample();
  }
  result.steps = sim.steps();
  result.simulated_time = sim.time();
  result.lost_particles = sim.lost_particles();
  result.final_particles = sim.particles();
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ballast::engine

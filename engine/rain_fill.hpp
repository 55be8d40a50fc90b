#pragma once
/// Rain filling: particles of a grading inserted without overlap above a region, falling under gravity in
/// batches until a target mass or height is reached, then left to settle.
#include <cstdint>
#include <random>
#include <vector>

#include "engine/fill_spec.hpp"
#include "engine/simulation.hpp"

namespace ballast::engine {

/// The sieve size of the particles' shape in the fill: 1 for lone spheres (size = diameter), else the
/// template's second-largest principal extent per unit scale. With the smallest sphere it can make.
struct FillShape {
  double sieve_size_per_scale = 1.0;  ///< m of sieve size per unit of scale (spheres: diameter per diameter)
  double smallest_sphere_per_size = 0.5;  ///< radius of the shape's smallest sphere per unit of sieve size
  double volume_per_cubed_size = 0.0;     ///< particle volume per sieve size cubed
  double bound_per_size = 0.5;            ///< bounding radius about the centre of mass per unit of sieve size
};
FillShape fill_shape(const Scene& scene, const FillSpec& fill);

/// Sets the scene's time step and Verlet skin from the smallest sphere the fill will make, so a scene that
/// starts with no particles can be stepped (fraction of its Rayleigh time as the scene says).
void prepare_fill_scene(Scene& scene, const FillSpec& fill);

class StateWriter;
class StateReader;

/// A rain fill taken one stretch at a time, so that a run can stop between stretches and resume from a
/// checkpoint (save/load) with the same random draws.
class RainFill {
 public:
  /// Throws SceneError for an inconsistent fill.
  RainFill(const Scene& scene, const FillSpec& fill);
  /// One stretch: a batch inserted and fallen to the bed, or 0.01 s of settling. False once the pack has
  /// settled (the simulation is then untouched). Throws SimulationError past fill.max_duration.
  bool advance(Simulation& sim);
  /// The fill as it stands in `sim` (after advance returned false).
  FillResult result(const Simulation& sim) const;
  /// The fill's own state (its phase and random draws); the simulation saves its own.
  void save(StateWriter& io) const;
  void load(StateReader& io);

 private:
  enum class Phase : std::uint8_t { Inserting, Settling, Done };
  double next_size();
  void resample(std::size_t count);
  void insert_batch(Simulation& sim);

  FillSpec fill_;
  FillShape shape_;
  double mass_per_cubed_size_ = 0.0, base_ = 0.0, slab_height_ = 0.0, gap_ = 0.0, fall_time_ = 0.0;
  Phase phase_ = Phase::Inserting;
  std::vector<double> sizes_;  // the seeded draw of sizes so far
  std::size_t next_ = 0;       // the next of sizes_ to insert
  std::mt19937_64 placement_;
  double inserted_mass_ = 0.0;
  std::vector<double> inserted_sizes_;
  double total_mass_ = 0.0;  // kg of active bodies when the insertion ended
};

/// Runs the fill in `sim` (built from a scene prepared with prepare_fill_scene). Throws SimulationError if
/// the pack has not settled within fill.max_duration, and SceneError for an inconsistent fill.
FillResult rain_fill(Simulation& sim, const Scene& scene, const FillSpec& fill, const ProgressCallback& progress = {});

}  // namespace ballast::engine

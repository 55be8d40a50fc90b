#pragma once
/// Rain filling: particles of a grading inserted without overlap above a region, falling under gravity in
/// batches until a target mass or height is reached, then left to settle.
#include <cstdint>
#include <vector>

#include "engine/grading.hpp"
#include "engine/simulation.hpp"

namespace ballast::engine {

/// The region to fill: a vertical cylinder (axis along z) or an axis-aligned box, from its base upward.
struct FillRegion {
  enum class Shape : std::uint8_t { Cylinder, Box };
  Shape shape = Shape::Cylinder;
  Vec3 base_centre = Vec3::Zero();  ///< cylinder: centre of its base disc, m
  double radius = 0.125;            ///< cylinder radius, m
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();  ///< box corners, m
};

/// What to rain, where, and when to stop.
struct FillSpec {
  FillRegion region;
  std::uint32_t material = 0;
  std::int32_t clump_template = kLoneSphere;  ///< the particles' shape: a template index, or lone spheres
  Grading grading = special_grade_ballast();
  double target_mass = 0.0;    ///< kg; 0: fill by height
  double target_height = 0.0;  ///< m above the region's base; 0: fill by mass
  std::uint64_t seed = 1;
  double settle_kinetic_energy = 1e-4;  ///< J per kg of fill below which the pack counts as settled
  double max_duration = 60.0;           ///< s of simulated time before the fill gives up
  double drop_speed = 0.5;              ///< m/s downward given to each inserted particle
};

/// What a fill produced.
struct FillResult {
  std::size_t particles = 0;
  double mass = 0.0;              ///< kg
  double fill_height = 0.0;       ///< m: the highest particle top above the base, once settled
  double bulk_density = 0.0;      ///< kg/m^3: mass over the region's cross-section times fill_height
  double settled_at = 0.0;        ///< s of simulated time when the settle criterion was met
  double kinetic_energy_per_mass = 0.0;  ///< J/kg at the end
  std::vector<double> sieve_sizes, target_passing_pct, realised_passing_pct;  ///< the grading achieved
};

/// The sieve size of the particles' shape in the fill: 1 for lone spheres (size = diameter), else the
/// template's second-largest principal extent per unit scale. With the smallest sphere it can make.
struct FillShape {
  double sieve_size_per_scale = 1.0;  ///< m of sieve size per unit of scale (spheres: diameter per diameter)
  double smallest_sphere_per_size = 0.5;  ///< radius of the shape's smallest sphere per unit of sieve size
  double volume_per_cubed_size = 0.0;     ///< particle volume per sieve size cubed
};
FillShape fill_shape(const Scene& scene, const FillSpec& fill);

/// Sets the scene's time step and Verlet skin from the smallest sphere the fill will make, so a scene that
/// starts with no particles can be stepped (fraction of its Rayleigh time as the scene says).
void prepare_fill_scene(Scene& scene, const FillSpec& fill);

/// Runs the fill in `sim` (built from a scene prepared with prepare_fill_scene). Throws SimulationError if
/// the pack has not settled within fill.max_duration, and SceneError for an inconsistent fill.
FillResult rain_fill(Simulation& sim, const Scene& scene, const FillSpec& fill, const ProgressCallback& progress = {});

}  // namespace ballast::engine

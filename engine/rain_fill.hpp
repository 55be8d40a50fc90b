#pragma once
/// Rain filling: particles of a grading inserted without overlap above a region, falling under gravity in
/// batches until a target mass or height is reached, then left to settle.
#include <cstdint>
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

/// Runs the fill in `sim` (built from a scene prepared with prepare_fill_scene). Throws SimulationError if
/// the pack has not settled within fill.max_duration, and SceneError for an inconsistent fill.
FillResult rain_fill(Simulation& sim, const Scene& scene, const FillSpec& fill, const ProgressCallback& progress = {});

}  // namespace ballast::engine

#pragma once
/// The description of a rain fill and what it produced (plain data, part of a Scene and of a RunResult).
#include <cstdint>
#include <vector>

#include "engine/grading.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// Marks a particle that is a lone sphere rather than a clump.
inline constexpr std::int32_t kLoneSphere = -1;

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
  /// m: no batch is inserted lower than this height, so that it clears walls standing in the region (the
  /// sleepers of a bed); by default batches start half a stone above the highest particle.
  double insert_above = -1e300;
  /// m: no particle is inserted reaching above this height, so that batches keep clear of walls parked
  /// over the region (the sleepers waiting above a bed's base layer). While the slab would reach it, the
  /// fill waits for the particles in flight to come down instead of inserting.
  double insert_below = 1e300;
};

/// What a fill produced.
struct FillResult {
  std::size_t particles = 0;      ///< inside the region (centre of mass over its cross-section)
  std::size_t spilled = 0;        ///< particles that ended outside the region (over a rim, say)
  double mass = 0.0;              ///< kg, of the particles inside the region
  double fill_height = 0.0;       ///< m: the highest top of a particle inside the region, above its base
  double bulk_density = 0.0;      ///< kg/m^3: mass over the region's cross-section times fill_height
  double settled_at = 0.0;        ///< s of simulated time when the settle criterion was met
  double kinetic_energy_per_mass = 0.0;  ///< J/kg at the end
  double settle_kinetic_energy = 0.0;    ///< J/kg: the threshold it was settled to
  std::vector<double> sieve_sizes, target_passing_pct, realised_passing_pct;  ///< the grading achieved
};

}  // namespace ballast::engine

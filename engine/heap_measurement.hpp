#pragma once
/// Measuring a heap of particles as the laboratory measures a repose-test heap: apex height H and base
/// radius L_i along n directions, alpha = arctan(n H / sum L_i) (seed paper, Eq. 2), after leaving out the
/// stray particles that rolled away; and a second estimate from the slope of the free surface.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/vec.hpp"

namespace ballast::engine {

/// The rule that decides what belongs to the heap and where its edge is (heap_measurement.cpp says why).
struct HeapRule {
  int directions = 4;  ///< n (1..360) equally spaced measuring directions, the first along +x
  /// Heap membership: the heap grows outward from the particles over the cylinder's disc through every
  /// particle whose surface lies within this gap of a heap particle's surface; a wider gap ends it. In mean
  /// particle sizes (as every length of the rule).
  double gap_diameters = 1.0;
  /// A direction's base radius L_i is the outermost reach of the heap particles whose centres lie within
  /// this distance of the direction's ray.
  double strip_half_width_diameters = 1.0;
  /// Below this apex height there is no heap (a scattered layer, not a cone).
  double min_height_diameters = 2.0;
  /// Below this fraction of the particles in the heap there is no heap (most rolled away).
  double min_heap_fraction = 0.5;
};

/// The spheres to measure (lone spheres and the spheres of clumps), world frame, floor at z = floor_z.
struct HeapInput {
  std::vector<Vec3> centres;           ///< m
  std::vector<double> radii;           ///< m
  std::vector<std::uint32_t> body;     ///< 0-based body per sphere: a clump is in or out as a whole
  std::vector<double> body_sizes;      ///< per body, m: its sieve size (a sphere's diameter); the rule's unit
  Vec3 axis_point = Vec3::Zero();      ///< a point on the cylinder's axis (vertical); the heap's centre, m
  double cylinder_radius = 0.125;      ///< m: the disc the heap is grown from
  double floor_z = 0.0;                ///< m
  /// Bodies no longer there to measure (they rolled out of the domain): strays for the heap fraction.
  std::size_t absent_bodies = 0;
};

/// The measured heap.
struct HeapMeasurement {
  bool heap = false;       ///< false: no heap (see reason); the angles below are then not meaningful
  std::string reason;      ///< why there is no heap, empty when there is one
  double apex_height = 0.0;                  ///< H: highest sphere top of the heap above the floor, m
  std::vector<double> base_radii;            ///< L_i, one per direction, m
  std::vector<double> direction_angles_deg;  ///< arctan(H / L_i) per direction
  double angle_of_repose_deg = 0.0;          ///< arctan(n H / sum L_i), Eq. 2
  /// Least-squares slope of the free surface per direction (the flat top over the cylinder's disc and the
  /// one-layer toe left out), and their mean; NaN for a direction with under three surface points.
  std::vector<double> slope_fit_angles_deg;
  double slope_fit_angle_deg = 0.0;
  std::size_t heap_bodies = 0, stray_bodies = 0;  ///< bodies in the heap, and left out as strays (absent ones too)
  double mean_size = 0.0;                         ///< m: mean particle size, the rule's length unit
};

/// Measures the heap; throws SceneError for inconsistent input or a bad rule (naming the field).
HeapMeasurement measure_heap(const HeapInput& input, const HeapRule& rule = {});

}  // namespace ballast::engine

#pragma once
// A ballast repose test written as a LIGGGHTS-PUBLIC 3.8 input deck (spheres of discrete size classes, the
// tube as an ASCII STL mesh, the floor a primitive plane), and what LIGGGHTS's log says about the run. The
// deck follows engine/repose_test.cpp and engine/rain_fill.cpp step by step; bench/peer.cpp runs both codes.
// LIGGGHTS syntax from its docs and source (src/fix_insert.cpp, fix_insert_pack.cpp, random_park.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/repose_test.hpp"

namespace ballast::bench {

/// The deck's settings that ballast's config does not hold.
struct DeckSettings {
  std::uint64_t seed = 1;             ///< picks LIGGGHTS's random seeds (primes > 10000, as it requires)
  std::string tube_stl = "tube.stl";  ///< the tube mesh, relative to the deck's folder
  std::string final_dump = "final.dump";
  std::string filled_dump = "filled.dump";  ///< the particles after the strike-off
  /// Solid fraction of each insertion batch's slab: LIGGGHTS's insert/pack fills the slab to it, where
  /// ballast's rain fill places particles until one finds no room (ballast_batch_solid_fraction).
  double batch_solid_fraction = 0.2;
};

/// The tube's facets around its circumference, and rows up its height. One row of long facets costs
/// LIGGGHTS no more than its primitive cylinder; 24 rows slowed the fill by 1.6x (measured: 12 batches of
/// the default case, 1.97, 1.89 and 1.19 M sphere-steps/s for 64 x 1, the primitive and 64 x 24).
struct TubeMesh {
  int segments = 64;
  int rows = 1;
};

/// Writes the test cylinder as an ASCII STL: an open tube of `segments` flat faces whose mid-lines touch the
/// cylinder's radius (so it holds what ballast's analytic cylinder holds; its corners lie R (1/cos(pi/N) - 1)
/// further out), standing on z = 0, normals inward. Throws std::runtime_error when it cannot be written.
void write_tube_stl(const std::string& path, double radius, double height, const TubeMesh& mesh = {});

/// The discrete size classes (diameters, m) and mass fractions of a grading: its classes as given, or the
/// geometric mean of each band of a sieve curve (how a sphere code's input usually approximates one).
struct SizeClasses {
  std::vector<double> sizes, mass_fractions;
};
SizeClasses size_classes(const engine::Grading& grading);

/// The mean solid fraction of a slab that ballast's rain fill places in one batch (rain_fill.cpp: random
/// spots inside the cylinder and the slab, 40 attempts per particle, the batch ends at the first particle
/// that finds no room), found by running that placement rule on its own for `batches` batches.
double ballast_batch_solid_fraction(const engine::ReposeTest& test, int batches = 40);

/// The LIGGGHTS input deck for the test (its materials, interactions, time step, fill, strike-off, lift and
/// settle rule). Throws engine::SceneError for what LIGGGHTS cannot express (clumps, a k_r override).
std::string liggghts_deck(const engine::ReposeTest& test, const DeckSettings& settings);

/// What a LIGGGHTS log of the deck reports.
struct LiggghtsLog {
  double sphere_steps = 0.0;  ///< sum over `run`s of steps times atoms
  std::uint64_t steps = 0;
  std::size_t filled_particles = 0;  ///< after the strike-off
  std::size_t batches = 0;
  double inserted_particles = 0.0;
  double simulated_time = 0.0;       ///< s
  double cylinder_clear_time = 0.0;  ///< s
  bool static_reached = false;
  double final_kinetic_energy_per_mass = 0.0;  ///< J/kg
  std::vector<std::string> warnings, errors;   ///< the deck's own PEER warnings and errors, and LIGGGHTS's
};

/// Reads a log written by the deck (`liggghts -log FILE`).
LiggghtsLog read_liggghts_log(const std::string& path);

}  // namespace ballast::bench

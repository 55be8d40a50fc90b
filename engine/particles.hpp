#pragma once
/// The hot per-particle data, as a structure of arrays.
#include <cstdint>
#include <vector>

#include "engine/vec.hpp"

namespace ballast::engine {

/// Spheres as parallel arrays; index i is the same particle in every array. Removed (lost) particles stay in
/// place with `active[i] == 0` so indices and contact histories keep their meaning.
struct ParticleArrays {
  std::vector<std::uint32_t> id;  ///< the particle's index in the scene file
  std::vector<std::uint32_t> material;
  std::vector<double> radius, mass, inertia;  ///< m, kg, kg m^2 (solid sphere: 2/5 m R^2)
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<Vec3> force, torque;
  std::vector<std::uint8_t> active;

  std::size_t size() const { return position.size(); }
};

}  // namespace ballast::engine

#pragma once
/// The hot per-particle data, as structures of arrays: rigid bodies (lone spheres and clumps) and the
/// spheres that make them up, which are what contacts see.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "engine/vec.hpp"

namespace ballast::engine {

/// Rigid bodies; index b is the same body in every array. A lone sphere is a body of one sphere. Removed
/// (lost) bodies stay in place with `active[b] == 0` so indices and contact histories keep their meaning.
struct ParticleArrays {
  std::vector<std::uint32_t> id;  ///< the particle's index in the scene file
  std::vector<std::uint32_t> material;
  std::vector<std::int32_t> clump_template;  ///< index into the scene's templates, or kLoneSphere
  std::vector<double> scale;                 ///< clumps: the template's lengths times this (1 for spheres)
  std::vector<double> radius;                ///< m: a lone sphere's radius; a clump's bounding radius about its centre of mass
  std::vector<double> mass;                  ///< kg
  std::vector<Vec3> inertia;                 ///< principal moments, kg m^2 (a sphere: 2/5 m R^2 thrice)
  std::vector<Vec3> position;                ///< centre of mass, m
  std::vector<Eigen::Quaterniond> orientation;  ///< principal frame to world
  std::vector<Eigen::Quaterniond> principal_frame;  ///< principal frame to the template's frame (clumps)
  /// The orientation of body b's template frame in the world, the quantity a scene file gives.
  Eigen::Quaterniond template_orientation(std::size_t b) const {
    return (orientation[b] * principal_frame[b].conjugate()).normalized();
  }
  std::vector<Vec3> velocity, angular_velocity;  ///< m/s, rad/s (world frame)
  std::vector<Vec3> angular_momentum;            ///< about the centre of mass, world frame, kg m^2/s
  std::vector<Vec3> force, torque;               ///< N, N m about the centre of mass
  std::vector<std::uint32_t> first_sphere, sphere_count;  ///< the body's spheres: a contiguous run
  std::vector<std::uint8_t> active;

  std::size_t size() const { return position.size(); }
};

/// The spheres of all bodies, contiguous per body. Contact laws work on these; their motion follows
/// their body's.
struct SphereArrays {
  std::vector<std::uint32_t> body;
  std::vector<std::uint32_t> material;
  std::vector<double> radius;           ///< m
  std::vector<Vec3> offset;             ///< centre relative to the body's centre of mass, principal frame, m
  std::vector<Vec3> arm;                ///< the same in the world frame (updated every step), m
  std::vector<Vec3> position, velocity;  ///< of the sphere's centre, world frame
  std::vector<Vec3> force, torque;       ///< N, N m about the sphere's centre, from its contacts
  std::vector<std::uint8_t> active;

  std::size_t size() const { return position.size(); }
};

/// How many of the flags are set (the active bodies or spheres).
inline std::size_t active_count(const std::vector<std::uint8_t>& active) {
  std::size_t n = 0;
  for (std::uint8_t a : active) n += a != 0;
  return n;
}

/// The mass of the active bodies, kg.
inline double active_mass(const ParticleArrays& bodies) {
  double mass = 0.0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies.active[i]) mass += bodies.mass[i];
  }
  return mass;
}

}  // namespace ballast::engine

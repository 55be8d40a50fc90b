#pragma once
/// A particle state flattened into the spheres that are drawn and exported, with the per-sphere fields.
#include <cstdint>
#include <vector>

#include "engine/vec.hpp"
#include "render/render_state.hpp"

namespace ballast::render {

/// Every sphere of every active body, world frame, SI units; index i is the same sphere in every array.
struct SphereSet {
  std::vector<engine::Vec3> centre;    ///< m
  std::vector<double> radius;          ///< m
  std::vector<std::uint32_t> body_id;  ///< the body's `id` (its index in the scene file)
  std::vector<engine::Vec3> velocity;  ///< of the sphere's centre, v + omega x arm, m/s
  std::vector<double> size;  ///< the body's sieve size: a sphere's diameter, a clump's middle extent, m

  std::size_t count() const { return centre.size(); }  ///< number of spheres
};

/// The spheres of `state`'s active bodies. A clump sphere's centre is position + q * (c - c_m) * scale, with
/// q the template frame's orientation and c_m the template's centre of mass from
/// engine::union_mass_properties (the body position is the centre of mass, and the engine's ClumpTemplate
/// spheres are not re-centred). Throws std::invalid_argument naming the body for a template index outside
/// `state.templates`.
SphereSet expand_spheres(const ParticleState& state);

/// Axis-aligned bounds of the spheres (centres plus radii), m.
struct Bounds {
  engine::Vec3 min = engine::Vec3::Zero();
  engine::Vec3 max = engine::Vec3::Zero();
  engine::Vec3 centre() const { return 0.5 * (min + max); }  ///< m
};

/// Bounds of the spheres; throws std::invalid_argument for an empty set.
Bounds sphere_bounds(const SphereSet& spheres);

}  // namespace ballast::render

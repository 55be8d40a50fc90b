#pragma once
// What the renderer tests share: small constructed states and pixel counting.
#include <cmath>

#include "render/picture.hpp"

namespace ballast::test {

using engine::Vec3;

/// Appends a lone sphere (radius m, centre m) as an active body with velocity v.
inline void add_sphere(render::ParticleState& state, const Vec3& centre, double radius,
                       const Vec3& v = Vec3::Zero()) {
  auto& p = state.particles;
  p.id.push_back(static_cast<std::uint32_t>(p.size()));
  p.clump_template.push_back(engine::kLoneSphere);
  p.scale.push_back(1.0);
  p.radius.push_back(radius);
  p.position.push_back(centre);
  p.orientation.push_back(Eigen::Quaterniond::Identity());
  p.principal_frame.push_back(Eigen::Quaterniond::Identity());
  p.velocity.push_back(v);
  p.angular_velocity.push_back(Vec3::Zero());
  p.active.push_back(1);
}

/// A cone heap resting on z = 0: spheres of radius r on a cubic lattice of spacing 2r, every sphere wholly
/// inside the cone of base radius `base_radius` and apex height `height`. Heights vary with x, so it looks
/// different from the front and from above.
inline render::ParticleState cone_of_spheres(double base_radius, double height, double r) {
  render::ParticleState state;
  for (double z = r; z < height; z += 2 * r)
    for (double x = -base_radius; x <= base_radius; x += 2 * r)
      for (double y = -base_radius; y <= base_radius; y += 2 * r) {
        // Radius of the cone at the sphere's top, less the sphere's radius: the sphere stays inside.
        const double allowed = base_radius * (1.0 - (z + r) / height) - r;
        if (std::hypot(x, y) <= allowed) add_sphere(state, Vec3(x, y, z), r);
      }
  return state;
}

/// Pixels of `image` that differ from `background`.
inline std::size_t count_not(const render::Image& image, render::Rgb background) {
  std::size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += !(image.at(x, y) == background);
  return n;
}

}  // namespace ballast::test

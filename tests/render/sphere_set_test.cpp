// Clumps become their spheres at body position + q (c - c_m) scale, and the per-sphere fields follow.
#include <catch2/catch.hpp>
#include <cmath>

#include "render_test_support.hpp"

namespace ballast::test {

TEST_CASE("A clump's spheres sit about its centre of mass, turned and scaled", "[render]") {
  // Two disjoint spheres, radii 1 and 2 at x = 0 and x = 4: the union's centre of mass is the
  // volume-weighted mean of the centres, (1 * 0 + 8 * 4) / 9 = 32 / 9 along x.
  render::ParticleState state;
  state.templates.push_back({"pair", {{Vec3(0, 0, 0), 1.0}, {Vec3(4, 0, 0), 2.0}}});
  auto& p = state.particles;
  p.id = {7};
  p.clump_template = {0};
  p.scale = {0.01};
  p.radius = {0.0};
  p.position = {Vec3(1.0, 2.0, 3.0)};
  // A quarter turn about z (template x to world y), stored as a principal frame plus a body orientation,
  // as the engine stores it: template_orientation() = orientation * conj(principal_frame).
  const Eigen::Quaterniond quarter(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  const Eigen::Quaterniond principal(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  p.orientation = {quarter * principal};
  p.principal_frame = {principal};
  p.velocity = {Vec3(0.5, 0, 0)};
  p.angular_velocity = {Vec3(0, 0, 2.0)};
  p.active = {1};
  const render::SphereSet s = render::expand_spheres(state);
  REQUIRE(s.count() == 2);
  const double com = 32.0 / 9.0;
  CHECK((s.centre[0] - Vec3(1.0, 2.0 - com * 0.01, 3.0)).norm() < 1e-9);
  CHECK((s.centre[1] - Vec3(1.0, 2.0 + (4.0 - com) * 0.01, 3.0)).norm() < 1e-9);
  CHECK(s.radius[0] == Approx(0.01));
  CHECK(s.radius[1] == Approx(0.02));
  CHECK(s.body_id[1] == 7);
  // v + omega x arm: arm (0, -com * 0.01, 0), omega 2 about z gives (2 * com * 0.01, 0, 0).
  CHECK((s.velocity[0] - Vec3(0.5 + 2.0 * com * 0.01, 0, 0)).norm() < 1e-9);
  // The sieve size of the pair is its middle principal extent: 4 (two diameters across y and z) x 0.01.
  CHECK(s.size[0] == Approx(0.04));
}

TEST_CASE("Inactive bodies are left out and colour fields follow the spheres", "[render]") {
  render::ParticleState state;
  add_sphere(state, Vec3(0, 0, 0.1), 0.01, Vec3(0, 3, 4));
  add_sphere(state, Vec3(0, 0, 0.5), 0.02);
  add_sphere(state, Vec3(0, 0, 0.9), 0.03);
  state.particles.active[1] = 0;
  const render::SphereSet s = render::expand_spheres(state);
  REQUIRE(s.count() == 2);
  CHECK(render::field_values(s, render::ColorField::Speed)[0] == Approx(5.0));
  CHECK(render::field_values(s, render::ColorField::Height)[1] == Approx(0.9));
  CHECK(render::field_values(s, render::ColorField::Size)[1] == Approx(0.06));
  const std::vector<render::Rgb> colors = render::sphere_colors(s, render::ColorField::Height);
  CHECK(colors[0] == render::viridis(0.0));
  CHECK(colors[1] == render::viridis(1.0));
  CHECK(render::viridis(0.0) == render::Rgb{68, 1, 84});
  CHECK(render::viridis(1.0) == render::Rgb{253, 231, 37});
  CHECK(!(render::category_color(1) == render::category_color(2)));
}

}  // namespace ballast::test

// A domain periodic along one axis. The references come from outside the periodic code: a collision across
// the faces is the same collision inside the box (physics does not depend on where the box's faces are),
// momentum is conserved through a contact across the faces (Newton's third law between a body and an
// image), and a layer at rest on a floor with frictionless side walls carries its whole weight on the floor
// (statics: nothing else can hold it up once the end walls are gone).
#include <catch2/catch.hpp>
#include <random>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "scenes.hpp"
#include "state_checks.hpp"

using namespace ballast::engine;
using namespace ballast::test;
using Catch::Matchers::Contains;

namespace {

constexpr double kRadius = 0.01;

// Two spheres meeting obliquely (line of centres in the x-z plane, 53 deg from x, a sliding component along
// y) while both drift along x at 5 m/s, centred at x0; the periodic box is x in [-0.05, 0.05].
Scene collision(bool periodic, double x0) {
  Scene s = one_material_scene(0.5, 0.5, 0.0);
  s.domain.min = Vec3(periodic ? -0.05 : -1.0, -1.0, -1.0);
  s.domain.max = Vec3(periodic ? 0.05 : 1.0, 1.0, 1.0);
  if (periodic) s.domain.periodic_axis = 0;
  s.neighbor.skin = 2e-6;  // the lists are rebuilt every step, so bodies are wrapped during the contact
  s.time.rayleigh_fraction = 0.05;
  const Vec3 n(0.6, 0.0, 0.8), drift(5.0, 0.0, 0.0), slide(0.0, 0.3, 0.0), centre(x0, 0.0, 0.0);
  const double half_gap = 5e-6;
  s.particles = {sphere(centre - n * (kRadius + half_gap), kRadius, drift + n * 0.5 + slide),
                 sphere(centre + n * (kRadius + half_gap), kRadius, drift - n * 0.5 - slide)};
  return s;
}

Vec3 momentum(const ParticleArrays& p) {
  Vec3 sum = Vec3::Zero();
  for (std::size_t b = 0; b < p.size(); ++b) sum += p.mass[b] * p.velocity[b];
  return sum;
}

// Adds material 1, frictionless against the ballast, for walls that must carry no tangential load.
void add_frictionless_material(Scene& s, double youngs_modulus) {
  s.materials.push_back({"frictionless", 2600.0, youngs_modulus, 0.24});
  Interaction frictionless = s.interactions[0];
  frictionless.material_b = 1;
  frictionless.static_friction = 0.0;
  s.interactions.push_back(frictionless);
}

// A layer of lone spheres (radii 4-6 mm, seeded) rained from a grid onto a floor between two frictionless
// side walls at x = +-0.05 m; periodic along y over [-0.05, 0.05].
Scene periodic_layer() {
  Scene s = one_material_scene(0.3, 0.5, 0.0);
  s.gravity = Vec3(0.0, 0.0, -9.81);
  s.materials[0].youngs_modulus = 5.45e8;
  add_frictionless_material(s, 5.45e8);
  s.domain.min = Vec3(-0.06, -0.05, -0.05);
  s.domain.max = Vec3(0.06, 0.05, 0.3);
  s.domain.periodic_axis = 1;
  WallSpec floor = floor_plane();
  WallSpec left, right;
  left.material = right.material = 1;
  left.shape = PlaneShape{Vec3(-0.05, 0.0, 0.0), Vec3::UnitX()};
  right.shape = PlaneShape{Vec3(0.05, 0.0, 0.0), -Vec3::UnitX()};
  s.walls = {floor, left, right};
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> radius(0.004, 0.006), jitter(-0.3, 0.3);
  constexpr int kAcross = 8;  // 12.5 mm apart, and the period holds exactly 8, so images keep that spacing too
  for (int layer = 0; layer < 4; ++layer) {
    for (int ix = 0; ix < kAcross; ++ix) {
      for (int iy = 0; iy < kAcross; ++iy) {
        const Vec3 at(-0.04375 + 0.0125 * ix, -0.05 + 0.0125 * iy, 0.008 + 0.0125 * layer);
        s.particles.push_back(sphere(at, radius(random), Vec3(jitter(random), jitter(random), 0.0)));
      }
    }
  }
  return s;
}

double weight(const ParticleArrays& p, const Vec3& gravity) {
  double sum = 0.0;
  for (std::size_t b = 0; b < p.size(); ++b) sum += p.active[b] ? p.mass[b] * -gravity.z() : 0.0;
  return sum;
}

}  // namespace

TEST_CASE("a collision across the periodic faces is the collision inside the box, with momentum kept",
          "[engine][periodic]") {
  // The second sphere crosses x = 0.05 during the contact, its partner does not: for those steps the pair
  // touches through the faces.
  const double x0 = 0.0438;
  Simulation periodic(collision(true, x0)), open_box(collision(false, x0));
  const Vec3 before = momentum(periodic.particles());
  int steps_across = 0;
  while (periodic.time() < 2e-4) {
    periodic.step();
    open_box.step();
    const ParticleArrays& p = periodic.particles();
    if (periodic.contact_count() == 1 && p.position[1].x() < 0.0 && p.position[0].x() > 0.0) ++steps_across;
  }
  REQUIRE(steps_across > 10);
  CHECK(periodic.contact_count() == 0);  // over: the spheres have rebounded
  const ParticleArrays& p = periodic.particles();
  const ParticleArrays& q = open_box.particles();
  for (std::size_t b = 0; b < 2; ++b) {
    for (int a = 0; a < 3; ++a) {
      CHECK(p.velocity[b][a] == Approx(q.velocity[b][a]).margin(1e-9));
      CHECK(p.angular_velocity[b][a] == Approx(q.angular_velocity[b][a]).margin(1e-6));
    }
    // The same place, one period along.
    const double wrapped = q.position[b].x() > 0.05 ? q.position[b].x() - 0.1 : q.position[b].x();
    CHECK(p.position[b].x() == Approx(wrapped).margin(1e-12));
  }
  // It was a real oblique collision: the normal speed reversed, and friction turned the spheres.
  CHECK(p.velocity[0].z() < 0.0);
  CHECK(p.angular_velocity[0].norm() > 1.0);
  const Vec3 after = momentum(p);
  for (int a = 0; a < 3; ++a) CHECK(after[a] == Approx(before[a]).margin(1e-15));
}

TEST_CASE("a settled periodic layer carries its whole weight on the floor, evenly along the period",
          "[engine][periodic]") {
  const Scene scene = periodic_layer();
  Simulation sim(scene);
  sim.advance_to(0.6);
  const ParticleArrays& p = sim.particles();
  REQUIRE(sim.lost_particles().empty());
  const double w = weight(p, scene.gravity);
  CHECK(sim.kinetic_energy() < 1e-6 * w);  // less than the energy of a micrometre's fall of the whole weight
  // Statics: the side walls are frictionless and nothing stands at the ends, so the floor holds it all.
  CHECK(sim.wall_loads()[0].force.z() == Approx(-w).epsilon(0.005));
  CHECK(std::abs(sim.wall_loads()[1].force.z()) < 1e-9 * w);
  // The floor's load by quarter of the period: a seam at the faces (bodies falling through, or piling up
  // where they touch no image) would load the quarters next to them unlike those in the middle.
  double quarter[4] = {0.0, 0.0, 0.0, 0.0};
  for (const WallContact& c : sim.wall_contacts(0)) {
    double y = p.position[c.body].y();
    y -= 0.1 * std::floor((y + 0.05) / 0.1);
    quarter[std::clamp(static_cast<int>((y + 0.05) / 0.025), 0, 3)] += c.force.z();
  }
  for (double q : quarter) CHECK(q / w == Approx(0.25).margin(0.08));
  // Every body is back in the box along the period, within the skin.
  for (std::size_t b = 0; b < p.size(); ++b) {
    CHECK(p.position[b].y() >= -0.05 - 0.003);
    CHECK(p.position[b].y() <= 0.05 + 0.003);
  }
}

TEST_CASE("a sphere knocks a clump that stands across the periodic faces, with momentum kept",
          "[engine][periodic][clump]") {
  Scene s = one_material_scene(0.5, 0.3, 0.0);
  s.gravity = Vec3(0.0, 0.0, -9.81);
  add_frictionless_material(s, 5.45e10);
  s.domain.min = Vec3(-0.1, -0.05, -0.05);
  s.domain.max = Vec3(0.1, 0.05, 0.2);
  s.domain.periodic_axis = 1;
  WallSpec floor = floor_plane();
  floor.material = 1;  // frictionless, so only the contact between the two moves anything along y
  s.walls = {floor};
  s.templates = {{"pair", {{Vec3(0.0, -0.009, 0.0), kRadius}, {Vec3(0.0, 0.009, 0.0), kRadius}}}};
  // The clump's centre at y = 0.046: its second sphere reaches beyond the face at 0.05 and its image stands
  // at y = -0.045, within 2 cm of the sphere rolling towards it.
  s.particles = {clump(0, Vec3(0.0, 0.046, kRadius)), sphere(Vec3(0.0, -0.023, kRadius), kRadius, Vec3(0.0, -0.5, 0.0))};
  Simulation sim(s);
  const Vec3 before = momentum(sim.particles());
  sim.advance_to(0.02);
  const ParticleArrays& p = sim.particles();
  CHECK(p.velocity[0].y() < -0.1);  // struck through the faces
  CHECK(p.velocity[1].y() > -0.4);
  CHECK(momentum(p).y() == Approx(before.y()).margin(1e-12));
  CHECK(sim.lost_particles().empty());
}

TEST_CASE("a periodic run resumes from a saved state to the same bits", "[engine][periodic][checkpoint]") {
  const Scene scene = periodic_layer();
  Simulation straight(scene);
  straight.advance_to(0.05);  // falling and striking the floor: contacts across the faces form and break
  const std::string state = saved(straight);
  Simulation resumed(scene);
  load(resumed, state);
  straight.advance_steps(3000);
  resumed.advance_steps(3000);
  CHECK(straight.neighbor_rebuilds() == resumed.neighbor_rebuilds());
  CHECK(same_bodies(straight.particles(), resumed.particles()));

  Scene open_ends = scene;
  open_ends.domain.periodic_axis = Domain::kNotPeriodic;
  Simulation other(open_ends);
  CHECK_THROWS_WITH(load(other, state), Contains("periodic axis"));
}

TEST_CASE("a periodic box that a contact could see two images in, or a wall could cut, is refused",
          "[engine][periodic][errors]") {
  Scene short_period = periodic_layer();
  short_period.domain.min.y() = -0.01;
  short_period.domain.max.y() = 0.01;  // 20 mm against 12 mm spheres and the skin
  CHECK_THROWS_WITH(Simulation(short_period), Contains("domain/periodic") && Contains("two particle sizes"));

  Scene across = periodic_layer();
  WallSpec end;
  end.shape = PlaneShape{Vec3(0.0, 0.04, 0.0), -Vec3::UnitY()};
  across.walls.push_back(end);
  CHECK_THROWS_WITH(Simulation(across), Contains("walls/3") && Contains("across the periodic axis"));

  Scene near_face = periodic_layer();
  WallSpec tube;
  tube.shape = CylinderShape{Vec3(0.0, 0.045, 0.0), Vec3::UnitZ(), 0.002, 0.05};
  near_face.walls.push_back(tube);
  CHECK_THROWS_WITH(Simulation(near_face), Contains("walls/3") && Contains("periodic faces"));

  // Particles too big for the period are refused before they are added: the run goes on without them.
  Simulation sim(periodic_layer());
  const std::size_t count = sim.particles().size();
  CHECK_THROWS_WITH(sim.add_particles({sphere(Vec3(0.0, 0.0, 0.2), 0.03)}), Contains("two particle sizes"));
  CHECK(sim.particles().size() == count);
  sim.advance_steps(10);
}

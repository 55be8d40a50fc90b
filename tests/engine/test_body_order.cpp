// The spatial order the engine keeps bodies in (body_order.hpp): the curve, the renumbering of contact
// histories, and that a run is the same physics whatever order the scene lists its particles in.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

#include "engine/body_order.hpp"
#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {

engine::ParticleArrays bodies_at(const std::vector<Vec3>& positions) {
  engine::ParticleArrays b;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    b.id.push_back(static_cast<std::uint32_t>(k));
    b.position.push_back(positions[k]);
    b.active.push_back(1);
  }
  return b;
}

// A pile of spheres dropped into a box with friction and rolling friction, listed in scene order or
// backwards; seeded.
engine::Scene dropped_pile(bool backwards) {
  engine::Scene s = test::one_material_scene(0.72, 0.56, 0.27);
  s.materials[0].youngs_modulus = 5.45e8;
  s.gravity = Vec3(0, 0, -9.81);
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      Vec3 normal = Vec3::Zero();
      normal[axis] = -side;
      engine::WallSpec w;
      w.shape = engine::PlaneShape{-normal * 0.06, normal};
      s.walls.push_back(w);
    }
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 216; ++k) {
    const Vec3 cell(k % 6, (k / 6) % 6, k / 36);
    const Vec3 at = Vec3::Constant(-0.05) + cell * 0.02 + Vec3(unit(rng), unit(rng), unit(rng)) * 0.001;
    s.particles.push_back(
        test::sphere(at, 0.006 + 0.002 * std::abs(unit(rng)), Vec3(unit(rng), unit(rng), 0) * 0.2));
  }
  if (backwards) std::reverse(s.particles.begin(), s.particles.end());
  s.threads = 1;
  return s;
}

}  // namespace

TEST_CASE("bodies are ordered along a Morton curve, inactive ones last by id", "[order]") {
  // Cells of 1 m from the lowest corner. Morton codes interleave x, y, z bits from the lowest: cell
  // (x, y, z) = (1,0,0) -> 1, (0,1,0) -> 2, (1,1,0) -> 3, (0,0,1) -> 4, (2,0,0) -> 8.
  engine::ParticleArrays b = bodies_at({{2.5, 0.5, 0.5},
                                        {1.5, 1.5, 0.5},
                                        {0.5, 0.5, 1.5},
                                        {0.5, 1.5, 0.5},
                                        {1.5, 0.5, 0.5},
                                        {0.5, 0.5, 0.5},
                                        {0.6, 0.5, 0.5},
                                        {9.0, 9.0, 9.0},
                                        {0.5, 0.6, 0.5}});
  b.active[7] = 0;  // inactive: its position does not count, not even for the lowest corner
  b.active[2] = 0;
  // Codes: 0 -> 8, 1 -> 3, 3 -> 2, 4 -> 1, 5, 6, 8 -> 0 (one cell: by z, then y, then x: 5, 6, 8).
  const std::vector<std::uint32_t> expected{5, 6, 8, 4, 3, 1, 0, 2, 7};
  CHECK(engine::spatial_order(b, 1.0) == expected);
  CHECK_THROWS_WITH(engine::spatial_order(b, 0.0), Catch::Contains("cell edge must be > 0"));
}

TEST_CASE("gathering bodies moves their spheres with them and renumbers both ways", "[order]") {
  // Three bodies of 1, 3 and 2 spheres, gathered as 2, 0, 1 and back.
  engine::ParticleArrays b = bodies_at({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
  engine::SphereArrays s;
  const std::vector<std::uint32_t> counts{1, 3, 2};
  for (std::uint32_t body = 0, first = 0; body < 3; first += counts[body], ++body) {
    b.first_sphere.push_back(first);
    b.sphere_count.push_back(counts[body]);
    for (std::uint32_t k = 0; k < counts[body]; ++k) {
      s.body.push_back(body);
      s.radius.push_back(10.0 * body + k);  // a label: body and place in the body
    }
  }
  b.material.assign(3, 0);
  b.clump_template.assign(3, 0);
  for (auto* v : {&b.scale, &b.radius, &b.mass}) v->assign(3, 1.0);
  for (auto* v : {&b.inertia, &b.velocity, &b.angular_velocity, &b.angular_momentum, &b.force, &b.torque})
    v->assign(3, Vec3::Zero());
  b.orientation.assign(3, Eigen::Quaterniond::Identity());
  b.principal_frame = b.orientation;
  s.material.assign(6, 0);
  for (auto* v : {&s.offset, &s.arm, &s.position, &s.velocity, &s.force, &s.torque})
    v->assign(6, Vec3::Zero());
  s.active.assign(6, 1);

  engine::ParticleArrays moved;
  engine::SphereArrays moved_spheres;
  const auto sphere_order = engine::gather_bodies(b, s, {2, 0, 1}, moved, moved_spheres);
  CHECK(moved.id == std::vector<std::uint32_t>{2, 0, 1});
  CHECK(moved.first_sphere == std::vector<std::uint32_t>{0, 2, 3});
  CHECK(moved.sphere_count == std::vector<std::uint32_t>{2, 1, 3});
  CHECK(sphere_order == std::vector<std::uint32_t>{4, 5, 0, 1, 2, 3});
  CHECK(moved_spheres.body == std::vector<std::uint32_t>{0, 0, 1, 2, 2, 2});
  CHECK(moved_spheres.radius == std::vector<double>{20, 21, 0, 10, 11, 12});

  engine::ParticleArrays back;
  engine::SphereArrays back_spheres;
  engine::gather_bodies(moved, moved_spheres, {1, 2, 0}, back, back_spheres);
  CHECK(back.id == b.id);
  CHECK(back.first_sphere == b.first_sphere);
  CHECK(back_spheres.body == s.body);
  CHECK(back_spheres.radius == s.radius);
}

TEST_CASE("renumbered contact histories are seen from the pair's new first sphere", "[order]") {
  // The tangential spring is the first sphere's displacement relative to the second's and the rolling
  // spring torque acts on the first (contact_law.hpp), so a pair whose spheres change places negates both.
  engine::PairHistories h;
  h.first = {0, 0, 1};
  h.second = {1, 2, 2};
  h.tangential = {{Vec3(1, 0, 0)}, {Vec3(0, 2, 0)}, {Vec3(0, 0, 3)}};
  h.rolling = {{Vec3(4, 0, 0)}, {Vec3(0, 5, 0)}, {Vec3(0, 0, 6)}};
  h.touching = {1, 0, 1};
  // Sphere 0 -> 2, 1 -> 0, 2 -> 1: pairs (0,1) -> (0,2) swapped; (0,2) -> (1,2) swapped; (1,2) -> (0,1) kept.
  const engine::PairHistories r = engine::renumbered(h, {2, 0, 1});
  CHECK(r.first == std::vector<std::uint32_t>{0, 0, 1});
  CHECK(r.second == std::vector<std::uint32_t>{1, 2, 2});
  CHECK(r.tangential[0].displacement == Vec3(0, 0, 3));
  CHECK(r.tangential[1].displacement == Vec3(-1, 0, 0));
  CHECK(r.tangential[2].displacement == Vec3(0, -2, 0));
  CHECK(r.rolling[0].spring_torque == Vec3(0, 0, 6));
  CHECK(r.rolling[1].spring_torque == Vec3(-4, 0, 0));
  CHECK(r.rolling[2].spring_torque == Vec3(0, -5, 0));
  CHECK(r.touching == std::vector<std::uint8_t>{1, 1, 0});
}

TEST_CASE("a scene listed backwards runs bit for bit the same", "[order][determinism]") {
  // The engine keeps bodies in an order set by their positions alone, so the listing changes nothing, not
  // even the order of a sum: every particle ends where it ends in the forward listing, to the bit.
  engine::Simulation forward(dropped_pile(false)), backward(dropped_pile(true));
  forward.advance_steps(8000);
  backward.advance_steps(8000);
  const engine::ParticleArrays &f = forward.particles(), &b = backward.particles();
  REQUIRE(f.size() == b.size());
  const std::size_t n = f.size();
  std::size_t same = 0;
  for (std::size_t k = 0; k < n; ++k) {
    same +=
        std::memcmp(f.position[k].data(), b.position[n - 1 - k].data(), sizeof(Vec3)) == 0 &&
        std::memcmp(f.angular_momentum[k].data(), b.angular_momentum[n - 1 - k].data(), sizeof(Vec3)) == 0;
  }
  CHECK(same == n);
  CHECK(forward.neighbor_rebuilds() == backward.neighbor_rebuilds());
  CHECK(forward.neighbor_rebuilds() > 10);  // the order was renewed many times
  CHECK(f.id[0] == 0);                      // and particles() is in scene order
  CHECK(b.position[0].z() < dropped_pile(true).particles[0].position.z() - 0.02);  // its top layer fell
}

TEST_CASE("a loaded pile keeps its springs while the spatial order renumbers its contacts",
          "[order][friction]") {
  // Four spheres stacked as a tetrahedron on a floor with friction: the top sphere's weight loads the
  // tangential springs of its contacts. A fifth sphere flies past, far from the pile and lower in x; the
  // order's grid starts at the bodies' lowest corner, so as the flyer goes the grid slides under the pile
  // and its pairs change their first sphere at rebuilds while their springs are loaded. A sphere that
  // touches nothing changes nothing else: the pile must do what it does alone, to rounding. A history
  // carried over with the wrong sign would reverse a spring and kick the pile. Both rolling models: the
  // elastic-plastic one keeps a rolling spring torque in each contact's history as well.
  const double r = 0.01;
  const auto model = GENERATE(engine::RollingModel::ConstantTorque, engine::RollingModel::ElasticPlastic);
  INFO("rolling model " << (model == engine::RollingModel::ConstantTorque ? "cdt" : "epsd"));
  auto pile = [&](bool with_flyer) {
    engine::Scene s = test::one_material_scene(0.5, 0.56, 0.1, model);
    s.materials[0].youngs_modulus = 5.45e8;
    s.gravity = Vec3(0, 0, -9.81);
    s.walls = {test::floor_plane()};
    const double side = 2.0 * r * 1.001;                                 // base spheres just apart
    const double base = side / std::sqrt(3.0);                           // circumradius of the triangle
    const double top = r + std::sqrt(4.0 * r * r - base * base) + 1e-5;  // just above its seat
    for (int k = 0; k < 3; ++k) {
      const double a = 2.0 * M_PI * k / 3.0 + 0.3;
      s.particles.push_back(test::sphere(Vec3(base * std::cos(a), base * std::sin(a), r + 1e-5), r));
    }
    s.particles.push_back(test::sphere(Vec3(0, 0, top), r));
    // Thrown up and away in -x: in the air for 0.41 s, 0.2 m (ten cells of the order) from the pile at the
    // end.
    if (with_flyer) s.particles.push_back(test::sphere(Vec3(-0.05, 0.0, 2.0 * r), r, Vec3(-0.4, 0.0, 2.0)));
    s.neighbor.skin_fraction = 0.1;  // frequent rebuilds, each one a chance for a pair to change places
    s.threads = 1;
    return s;
  };
  engine::Simulation alone(pile(false)), watched(pile(true));
  alone.advance_to(0.4);
  watched.advance_to(0.4);
  double worst_position = 0.0, worst_velocity = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    worst_position =
        std::max(worst_position, (watched.particles().position[k] - alone.particles().position[k]).norm());
    worst_velocity =
        std::max(worst_velocity, (watched.particles().velocity[k] - alone.particles().velocity[k]).norm());
  }
  INFO("largest difference from the pile alone: " << worst_position << " m, " << worst_velocity << " m/s; "
                                                  << watched.neighbor_rebuilds() << " rebuilds");
  // A reversed spring moves a sphere by about twice its tangential deflection (some 1e-7 m here) at some
  // 1e-4 m/s or more; rounding in sums taken in another order gives far less.
  CHECK(worst_position < 1e-10);
  CHECK(worst_velocity < 1e-8);
  CHECK(watched.neighbor_rebuilds() > 20);
  CHECK(watched.particles().position[4].x() < -0.2);  // the flyer went its way
  // And the top sphere rests on the three: the springs were loaded.
  CHECK(alone.particles().position[3].z() > 2.5 * r);
  CHECK(alone.particles().velocity[3].norm() < 1e-4);
}

TEST_CASE("the spatial order changes nothing but the order of sums", "[order][clumps]") {
  // Spheres of many sizes and clumps of two scales, thrown about in a box with friction and rolling
  // friction: every body's mass, inertia, radius and spheres differ, so a per-body or per-sphere value
  // left behind when the bodies are renumbered would show at once. With and without the spatial order,
  // the runs may differ only by rounding, from sums taken in another order (a pair seen from its other
  // sphere gives the same force negated, exactly). Here no sphere has two contacts at once, so they agree
  // to the bit; leaving one array out of the renumbering fails the test (tried).
  auto scene = [](bool ordered) {
    engine::Scene s = dropped_pile(false);
    s.particles.resize(60);
    s.templates = {{"pair", {{Vec3(-0.004, 0, 0), 0.005}, {Vec3(0.004, 0, 0), 0.004}}}};
    for (std::size_t k = 0; k < s.particles.size(); k += 3) {
      engine::ParticleSpec& p = s.particles[k];
      p.clump_template = 0;
      p.scale = k % 2 ? 0.8 : 1.1;
      p.orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * static_cast<double>(k), Vec3(1, 2, 3).normalized()));
    }
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (engine::ParticleSpec& p : s.particles) p.velocity = Vec3(unit(rng), unit(rng), unit(rng));  // m/s
    s.neighbor.spatial_order = ordered;
    return s;
  };
  engine::Simulation ordered(scene(true)), listed(scene(false));
  ordered.advance_steps(6000);
  listed.advance_steps(6000);
  REQUIRE(ordered.neighbor_rebuilds() == listed.neighbor_rebuilds());
  double worst = 0.0, moved = 0.0;
  const engine::Scene start = scene(true);
  for (std::size_t k = 0; k < start.particles.size(); ++k) {
    worst = std::max(worst, (ordered.particles().position[k] - listed.particles().position[k]).norm());
    worst = std::max(
        worst, 1e-3 *
                   (ordered.particles().angular_momentum[k] - listed.particles().angular_momentum[k]).norm() /
                   (listed.particles().mass[k] * 0.005));  // as a surface speed in mm/s
    moved = std::max(moved, (listed.particles().position[k] - start.particles[k].position).norm());
  }
  INFO("largest difference " << worst << " m; largest move " << moved << " m; " << ordered.contact_count()
                             << " contacts; " << ordered.neighbor_rebuilds() << " rebuilds");
  CHECK(worst < 1e-9);
  CHECK(moved > 0.01);
  CHECK(ordered.contact_count() > 0);
}

// The batched sphere-sphere law against the per-contact law it replaces in the step: the same force,
// torques and tangential history, bit for bit, in every build of the batch this processor runs, and for
// every batch length (full batches and short tails). The per-contact law itself is checked against
// analytic results elsewhere (Hertz contact time, restitution, sliding, rolling to rest); this test is what
// lets those results stand for the batch.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "engine/contact_law.hpp"
#include "engine/pair_batch.hpp"

using namespace ballast::engine;

namespace {

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

// Spheres in overlapping pairs, with every case the law branches on: lone spheres and clump members
// (levers from the arms), sticking and sliding springs, a spring out of the contact plane, none at all,
// a contact opening fast enough that its normal force is negative, equal spins (no rolling torque), the
// constant-torque model and none, and centres that coincide.
struct Contacts {
  std::vector<std::uint32_t> first, second, body, material, sphere_count;
  std::vector<double> radius, effective_radius, effective_mass, inverse_smallest_inertia, smallest_inertia,
      mass;
  std::vector<Vec3> position, velocity, arm, angular_velocity;
  std::vector<TangentialHistory> tangential;
  std::vector<RollingHistory> rolling;
  std::vector<Vec3> force, torque_first, torque_second;
  std::vector<PairParameters> table;

  // `lever` and `capped`: the constant torque's conventions for the pairs that roll.
  Contacts(std::size_t pairs, RollingLever lever, bool capped, TangentialSpring spring = TangentialSpring::Rotate) {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), share(0.0, 1.0);
    const auto vec = [&] { return Vec3(unit(random), unit(random), unit(random)); };
    Material stone{"stone", 2600.0, 5.45e8, 0.25};
    Interaction with_rolling, without_rolling;
    with_rolling.restitution = 0.72;
    with_rolling.static_friction = 0.56;
    with_rolling.rolling_friction = 0.27;
    with_rolling.rolling_model = RollingModel::ConstantTorque;
    with_rolling.rolling_lever = lever;
    with_rolling.rolling_torque_cap = capped;
    without_rolling.restitution = 0.5;
    without_rolling.static_friction = 0.3;
    without_rolling.rolling_model = RollingModel::None;
    with_rolling.tangential_spring = without_rolling.tangential_spring = spring;
    table = {pair_parameters(stone, stone, with_rolling), pair_parameters(stone, stone, without_rolling),
             pair_parameters(stone, stone, without_rolling), pair_parameters(stone, stone, with_rolling)};
    for (std::size_t p = 0; p < pairs; ++p) {
      const auto i = static_cast<std::uint32_t>(2 * p), j = i + 1;
      const double ri = 0.01 + 0.02 * share(random), rj = 0.01 + 0.02 * share(random);
      const Vec3 normal = vec().normalized();
      const double overlap = (p % 13 == 5 ? 1.0 : 0.02 * share(random)) * std::min(ri, rj);
      const Vec3 xj(unit(random), unit(random), unit(random));
      const Vec3 xi = p % 17 == 3 ? xj : Vec3(xj + normal * (ri + rj - overlap));
      position.insert(position.end(), {xi, xj});
      radius.insert(radius.end(), {ri, rj});
      const double speed = p % 11 == 4 ? 5.0 : 0.2;  // opening fast: a negative normal force
      velocity.insert(velocity.end(),
                      {Vec3(normal * speed * share(random) + 0.1 * vec()), Vec3(0.1 * vec())});
      for (std::uint32_t s : {i, j}) {
        body.push_back(s);
        const bool lone = (p + s) % 3 != 0;
        sphere_count.push_back(lone ? 1 : 10);
        arm.push_back(lone ? Vec3::Zero() : Vec3(0.02 * vec()));
        material.push_back(0);
        mass.push_back(0.05 + share(random));
        smallest_inertia.push_back(1e-5 * (1.0 + share(random)));
        inverse_smallest_inertia.push_back(1.0 / smallest_inertia.back());
      }
      if (p % 5 == 2) material[j] = 1;  // no rolling model
      const Vec3 spin(10.0 * unit(random), 10.0 * unit(random), 10.0 * unit(random));
      angular_velocity.insert(angular_velocity.end(), {spin, p % 7 == 1 ? spin : Vec3(10.0 * vec())});
      effective_radius.push_back(ri * rj / (ri + rj));
      effective_mass.push_back(mass[i] * mass[j] / (mass[i] + mass[j]));
      TangentialHistory h;
      if (p % 4 == 1) h.displacement = normal.cross(vec()) * 1e-6;  // in the plane, sticking
      if (p % 4 == 2) h.displacement = vec() * 1e-3;                // out of it, sliding
      tangential.push_back(h);
      first.push_back(i);
      second.push_back(j);
    }
    rolling.resize(pairs);
    force.resize(pairs);
    torque_first.resize(pairs);
    torque_second.resize(pairs);
  }

  PairBatchArrays arrays() {
    PairBatchArrays a;
    a.first = first.data();
    a.second = second.data();
    a.effective_radius = effective_radius.data();
    a.effective_mass = effective_mass.data();
    a.tangential = tangential.data();
    a.rolling = rolling.data();
    a.force = force.data();
    a.torque_first = torque_first.data();
    a.torque_second = torque_second.data();
    a.position = position.data();
    a.velocity = velocity.data();
    a.arm = arm.data();
    a.radius = radius.data();
    a.body = body.data();
    a.material = material.data();
    a.angular_velocity = angular_velocity.data();
    a.sphere_count = sphere_count.data();
    a.inverse_smallest_inertia = inverse_smallest_inertia.data();
    a.smallest_inertia = smallest_inertia.data();
    a.mass = mass.data();
    a.table = table.data();
    a.materials = 2;
    a.dt = 2.6e-5;
    return a;
  }
};

}  // namespace

TEST_CASE("the batched pair law matches the per-contact law bit for bit", "[contact][pair_batch]") {
  const std::size_t pairs = 203;
  const auto lever = GENERATE(RollingLever::Contact, RollingLever::Effective);
  const bool capped = GENERATE(true, false);
  const auto spring = GENERATE(TangentialSpring::Rotate, TangentialSpring::Project);
  INFO("rolling lever " << rolling_lever_name(lever) << ", torque cap " << capped << ", tangential spring "
                        << tangential_spring_name(spring));
  Contacts reference(pairs, lever, capped, spring);
  const PairBatchArrays ref = reference.arrays();
  std::vector<double> reference_overlap(pairs);
  std::size_t sliding = 0, pulling = 0;
  for (std::uint32_t p = 0; p < pairs; ++p) {
    const TangentialHistory before = reference.tangential[p];
    reference_overlap[p] = touching_pair_contact(ref, p);
    // The case list above must really reach the branches: springs that slid were shortened.
    if (before.displacement.norm() > 1e-4) ++sliding;
    const Vec3 n = (reference.position[ref.first[p]] - reference.position[ref.second[p]]).normalized();
    if (reference.force[p].dot(n) < 0.0) ++pulling;
  }
  CHECK(sliding > 20);
  CHECK(pulling > 5);

  for (int width : {2, 4, 8}) {
    if (!pair_law_supported(width)) {
      WARN("this processor does not run the " << width << "-lane build of the pair law; it is not tested");
      continue;
    }
    for (std::size_t count : {std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{9}, pairs}) {
      Contacts batch(pairs, lever, capped, spring);
      std::vector<std::uint32_t> list(count);
      for (std::size_t k = 0; k < count; ++k) list[k] = static_cast<std::uint32_t>(k * (pairs / count));
      std::vector<double> overlap(count);
      touching_pairs_batch(batch.arrays(), list.data(), count, overlap.data(), width);
      for (std::size_t k = 0; k < count; ++k) {
        const std::uint32_t p = list[k];
        INFO("width " << width << ", batch of " << count << ", pair " << p);
        CHECK(std::memcmp(&overlap[k], &reference_overlap[p], sizeof(double)) == 0);
        CHECK(same_bits(batch.force[p], reference.force[p]));
        CHECK(same_bits(batch.torque_first[p], reference.torque_first[p]));
        CHECK(same_bits(batch.torque_second[p], reference.torque_second[p]));
        CHECK(same_bits(batch.tangential[p].displacement, reference.tangential[p].displacement));
      }
    }
  }
}

TEST_CASE("a tangential spring whose contact plane turns keeps its length, or loses the cosine when projected",
          "[contact][tangential]") {
  // A sticking spring d in the plane normal to z; the normal then turns by theta about x. With no relative
  // motion, one step leaves |d| turned into the new plane (ballast's "rotate"), or d - n (n . d), of length
  // sqrt(|d|^2 - (n . d)^2), projected (LIGGGHTS's tangential_model_history, "project").
  const double theta = 0.3;
  const Vec3 d(1e-6, 2e-6, 0.0);
  const Vec3 n(0.0, -std::sin(theta), std::cos(theta));
  Material stone{"stone", 2600.0, 5.45e8, 0.25};
  Interaction sticky;
  sticky.static_friction = 10.0;  // no sliding at this spring
  sticky.rolling_model = RollingModel::None;
  ContactGeometry g;
  g.normal = n;
  g.overlap = 1e-5;
  g.effective_radius = 0.01;
  g.effective_mass = 0.05;
  g.relative_velocity = Vec3::Zero();
  for (const TangentialSpring spring : {TangentialSpring::Rotate, TangentialSpring::Project}) {
    sticky.tangential_spring = spring;
    TangentialHistory h;
    h.displacement = d;
    hertz_mindlin(pair_parameters(stone, stone, sticky), g, h, 1e-5);
    CHECK(std::abs(h.displacement.dot(n)) < 1e-20);  // in the new plane either way
    const double expected = spring == TangentialSpring::Rotate
                                ? d.norm()
                                : std::sqrt(d.squaredNorm() - n.dot(d) * n.dot(d));  // 1.922e-6 m
    CHECK(h.displacement.norm() == Approx(expected).epsilon(1e-12));
  }
}

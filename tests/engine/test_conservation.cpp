// Energy conservation and bit-identical results, whatever the thread count.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "engine/simulation.hpp"
#include "scenes.hpp"

using namespace ballast;
using engine::Vec3;

namespace {

// Six frictionless walls of a cube [-half, half]^3 of the scene's one material.
void add_box(engine::Scene& s, double half) {
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      engine::WallSpec w;
      Vec3 normal = Vec3::Zero();
      normal[axis] = -side;
      w.shape = engine::PlaneShape{-normal * half, normal};
      s.walls.push_back(w);
    }
  }
}

// Spheres on a jittered lattice inside the box, with random velocities; fixed by `seed`.
void fill_box(engine::Scene& s, int count, double half, double radius, double speed, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int per_side = static_cast<int>(std::ceil(std::cbrt(count)));
  const double spacing = 2.0 * half / per_side;
  for (int k = 0; k < count; ++k) {
    const Vec3 cell(k % per_side, (k / per_side) % per_side, k / (per_side * per_side));
    const double r = radius * (0.8 + 0.2 * std::abs(unit(rng)));
    Vec3 jitter(unit(rng), unit(rng), unit(rng));
    const Vec3 position = Vec3::Constant(-half) + (cell + Vec3::Constant(0.5)) * spacing +
                          jitter * (0.5 * spacing - r) * 0.9;
    s.particles.push_back(test::sphere(position, r, Vec3(unit(rng), unit(rng), unit(rng)) * speed));
  }
}

// Kinetic plus Hertz elastic energy, 8/15 E* sqrt(R*) delta^(5/2) per contact (the integral of Eq. 8).
double total_energy(const engine::Simulation& sim, const engine::Scene& s, double half) {
  const auto& p = sim.particles();
  const engine::Material& m = s.materials[0];
  const double e_eff = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  double energy = sim.kinetic_energy();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double overlap = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
      if (overlap > 0) {
        const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        energy += 8.0 / 15.0 * e_eff * std::sqrt(r_eff) * std::pow(overlap, 2.5);
      }
    }
    for (int axis = 0; axis < 3; ++axis) {
      for (double side : {-1.0, 1.0}) {
        const double overlap = p.radius[i] - (half - side * p.position[i][axis]);
        if (overlap > 0) energy += 8.0 / 15.0 * e_eff * std::sqrt(p.radius[i]) * std::pow(overlap, 2.5);
      }
    }
  }
  return energy;
}

}  // namespace

TEST_CASE("1000 elastic frictionless spheres in a closed box keep their energy", "[conservation]") {
  // Conservation of energy: with e = 1 and mu = 0 nothing dissipates; velocity Verlet keeps the total
  // (kinetic + elastic) within 1% over 1e5 steps (issue 2).
  const double half = 0.15;
  engine::Scene s = test::one_material_scene(1.0, 0.0, 0.0, engine::RollingModel::None);
  s.materials[0].youngs_modulus = 5.45e8;  // softer: more collisions in 1e5 steps
  add_box(s, half);
  fill_box(s, 1000, half, 0.008, 1.0, 7);
  engine::Simulation sim(s);
  const double start = total_energy(sim, s, half);
  double worst = 0.0;
  for (int block = 0; block < 10; ++block) {
    for (int k = 0; k < 10000; ++k) sim.step();
    worst = std::max(worst, std::abs(total_energy(sim, s, half) / start - 1.0));
  }
  INFO("worst relative energy change " << worst << " after " << sim.steps() << " steps");
  CHECK(sim.steps() == 100000);
  CHECK(worst < 0.01);
  CHECK(sim.lost_particles().empty());
}

namespace {

engine::Scene settling_scene(int threads, const engine::SharingPolicy& sharing = {}) {
  engine::Scene s = test::one_material_scene(0.72, 0.56, 0.27, engine::RollingModel::ConstantTorque);
  s.materials[0].youngs_modulus = 5.45e8;
  s.gravity = Vec3(0, 0, -9.81);
  add_box(s, 0.12);
  fill_box(s, 1000, 0.12, 0.008, 0.3, 11);
  s.threads = threads;
  s.min_items_to_share = 0;  // 1000 spheres would otherwise run on one thread whatever `threads` says
  s.thread_sharing = sharing;
  return s;
}

// One step at a time, or in runs of advance_steps, whose force passes also start the next step's drift.
std::vector<Vec3> settle(int threads, bool in_runs = false, const engine::SharingPolicy& sharing = {}) {
  engine::Simulation sim(settling_scene(threads, sharing));
  if (in_runs) {
    for (int k = 0; k < 3; ++k) sim.advance_steps(1000);
  } else {
    for (int k = 0; k < 3000; ++k) sim.step();
  }
  return sim.particles().position;
}

bool bit_identical(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST_CASE("a 1000-sphere settling run is bit-identical with 1 and 2 threads, when repeated and in runs of steps",
          "[conservation][determinism]") {
  // Forces are summed per particle in pair-list order and wall loads per fixed chunk, so neither the thread
  // count nor thread timing changes a single bit.
  const auto one = settle(1);
  const auto two = settle(2);
  const auto again = settle(2);
  CHECK(bit_identical(one, two));
  CHECK(bit_identical(two, again));
  CHECK(bit_identical(one, settle(1, true)));
  CHECK(bit_identical(one, settle(2, true)));
  // Whether the pool shares its loops or runs them alone (SharingPolicy) changes no bit either: shared all
  // the way (no look for 2^30 runs), and changing way every few steps (periods of 8-16 runs, looks of 4).
  engine::SharingPolicy always;
  always.first_period = always.max_period = 1u << 30;
  engine::SharingPolicy flipping;
  flipping.first_period = 8;
  flipping.max_period = 16;
  flipping.look_runs = 4;
  flipping.warm_up_runs = 1;
  CHECK(bit_identical(one, settle(2, true, always)));
  CHECK(bit_identical(one, settle(2, true, flipping)));
  CHECK(bit_identical(one, settle(2, false, flipping)));
  // And something did happen: the pack fell.
  const auto start = settling_scene(1).particles;
  double mean_drop = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) mean_drop += start[i].position.z() - one[i].z();
  CHECK(mean_drop / start.size() > 1e-3);
}

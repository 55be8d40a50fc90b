#pragma once
// The scaled repose test shared by the engine's repose and checkpoint tests.
#include <cstdint>

#include "engine/ballast_shapes.hpp"
#include "engine/repose_test.hpp"

namespace ballast::test {

// A 100 mm x 100 mm cylinder lifted at 0.1 m/s, particles of 17-22 mm sieve size, the paper's materials at
// 5.45e8 Pa: about a hundred particles, a second or two of simulated time.
inline engine::ReposeTest small_test(double static_friction, double rolling_friction, std::uint64_t seed,
                                     bool clumps) {
  using namespace engine;
  ReposeTest t;
  t.cylinder_diameter = 0.1;
  t.cylinder_height = 0.1;
  t.lift_speed = 0.1;
  t.materials = {
      {"ballast", 2600.0, 5.45e8, 0.24}, {"floor", 2600.0, 5.45e8, 0.24}, {"pvc", 1400.0, 5.45e8, 0.38}};
  t.interactions = {
      {kReposeBallast,
       kReposeBallast,
       0.72,
       static_friction,
       rolling_friction,
       RollingModel::ConstantTorque,
       {},
       0.3},
      {kReposeBallast, kReposeFloor, 0.72, 0.52, rolling_friction, RollingModel::ConstantTorque, {}, 0.3},
      {kReposeBallast, kReposeCylinder, 0.72, 0.0, 0.0, RollingModel::None, {}, 0.3}};
  t.grading = grading_from_sieve_curve({0.017, 0.022}, {0.0, 100.0}, "test: one narrow band");
  if (clumps) {
    t.templates = {builtin_shape("ballast_blocky", ShapeFillSettings{4}).clump};
    t.clump_template = 0;
  }
  t.seed = seed;
  t.threads = 1;
  t.static_kinetic_energy = 1e-4;
  t.max_settle_time = 5.0;
  return t;
}

}  // namespace ballast::test

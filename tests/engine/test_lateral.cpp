// The lateral resistance test (seed paper 6.2) on a bed small enough for the suite: its geometry, its
// readings, and a whole run on a short sleeper pushed fast, checked against statics (the sleepers' weight
// carried by the bed), Newton's third law (the sleeper's load is the sum of what its contacts exert on the
// particles) and a restart from a checkpoint (the same bits).
#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>

#include "engine/errors.hpp"
#include "engine/lateral_test.hpp"
#include "lateral_scenes.hpp"
#include "state_checks.hpp"

using namespace ballast::engine;
using Catch::Matchers::Contains;
using ballast::test::scratch_file;
using ballast::test::tiny_bed;

TEST_CASE("the sleeper prism is a closed outward mesh with the trapezoid's volume", "[lateral]") {
  SleeperSpec s;  // the Type-III default: 2.6 m, 0.32 / 0.22 m wide, 0.23 m high
  const MeshMassProperties mp = mesh_mass_properties(sleeper_prism(s), s.mass);
  // Volume of a prism: length x (a + b) / 2 x h = 2.6 x 0.27 x 0.23 = 0.16146 m^3.
  CHECK(mp.volume == Approx(2.6 * 0.5 * (0.32 + 0.22) * 0.23).epsilon(1e-12));
  // Centroid of a trapezoid above its longer base: h (a + 2b) / (3 (a + b)) = 0.23 x 0.76 / 1.62.
  CHECK(mp.centre_of_mass.z() == Approx(0.23 * (0.32 + 2 * 0.22) / (3 * (0.32 + 0.22))).epsilon(1e-12));
  CHECK(mp.centre_of_mass.x() == Approx(0.0).margin(1e-12));
  CHECK(mp.centre_of_mass.y() == Approx(0.0).margin(1e-12));
}

TEST_CASE("sleeper faces are told by their outward normals", "[lateral]") {
  CHECK(sleeper_face(Vec3(0, 0, -1)) == SleeperFace::Base);
  CHECK(sleeper_face(Vec3(0, 0, 1)) == SleeperFace::Top);
  CHECK(sleeper_face(Vec3(1, 0, 0)) == SleeperFace::Shoulder);
  CHECK(sleeper_face(Vec3(-1, 0, 0)) == SleeperFace::Shoulder);
  CHECK(sleeper_face(Vec3(0, 0.976, 0.217)) == SleeperFace::Cribs);  // a tapered side of the prism
}

TEST_CASE("the readings are straight-line fits over their windows and the plateau a mean", "[lateral]") {
  PushSpec push;
  push.distance = 0.01;
  push.readings = {0.002, 0.01};
  push.reading_window = 0.001;
  push.plateau_fraction = 0.2;
  std::vector<LateralSample> curve;
  for (int k = 1; k <= 100; ++k) {
    LateralSample s;
    s.displacement = 1e-4 * k;
    s.lateral_force = 1000.0 + 5e5 * s.displacement;  // 1 kN + 0.5 kN/mm
    curve.push_back(s);
  }
  const std::vector<LateralReading> r = lateral_readings(curve, push);
  REQUIRE(r.size() == 2);
  CHECK(r[0].force == Approx(2000.0).epsilon(1e-9));
  CHECK(r[0].slope == Approx(5e5).epsilon(1e-9));
  CHECK(r[0].window_low == Approx(0.0015));
  CHECK(r[1].force == Approx(6000.0).epsilon(1e-9));  // one-sided against the push's end
  CHECK(r[1].window_high == Approx(0.01));
  double from = 0.0;
  // The mean of the samples over the last 2 mm: 1000 + 5e5 x the mean of 8.0 .. 10.0 mm = 5500 N.
  CHECK(lateral_plateau(curve, push, from) == Approx(5500.0).epsilon(1e-9));
  CHECK(from == Approx(0.008));
}

TEST_CASE("bad beds are refused with the field named", "[lateral]") {
  LateralTest wide = tiny_bed(3);
  wide.sleeper.base_width = 0.15;
  CHECK_THROWS_WITH(lateral_scene(wide), Contains("bed/sleeper_spacing") && Contains("no crib"));
  LateralTest even = tiny_bed(2);
  CHECK_THROWS_WITH(lateral_scene(even), Contains("bed/sleepers"));
  LateralTest reading = tiny_bed();
  reading.push.readings = {0.02};
  CHECK_THROWS_WITH(lateral_scene(reading), Contains("push/readings"));
  LateralTest huge = tiny_bed();
  huge.max_particles = 100;
  CHECK_THROWS_WITH(lateral_scene(huge), Contains("max_particles"));
  LateralTest tight = tiny_bed();
  tight.bed.ends = CellEnds::Periodic;
  tight.bed.sleeper_spacing = 0.13;  // 2.5 cm either side of the sleeper: a 25 mm stone and its 5 mm skin need 3
  CHECK_THROWS_WITH(lateral_scene(tight), Contains("bed/sleeper_spacing") && Contains("periodic"));
  LateralTest unsettled = tiny_bed();
  unsettled.static_kinetic_energy = 1e-12;  // a bed never that still
  unsettled.max_settle_time = 0.05;
  CHECK_THROWS_WITH(run_lateral_test(unsettled), Contains("max_settle_time"));
}

TEST_CASE("a tiny bed resists the push with a curve that rises and levels off", "[lateral][slow]") {
  // Fine samples over a short push: in a bed this small the resistance is mobilised within a tenth of a
  // millimetre (about 25 N in the first 0.02 mm, 35 N by 0.1 mm at seed 1), then holds.
  LateralTest t = tiny_bed();
  t.push.distance = 0.002;
  t.push.sample_interval = 0.00002;
  t.push.readings = {0.001, 0.002};
  const LateralResult r = run_lateral_test(t);
  INFO("bodies " << r.body_count << ", bed density " << r.density.whole_bed << " kg/m^3, plateau " << r.plateau);
  REQUIRE(r.body_count > 200);
  REQUIRE(r.curve.size() >= 95);

  // Statics: at rest before the push the bed carries the sleeper's weight (3 kg x 9.81 = 29.43 N).
  REQUIRE(r.sleeper_load.size() == 1);
  CHECK(r.sleeper_load[0] == Approx(t.sleeper.mass * 9.81).epsilon(0.05));

  // Newton's third law: the faces' shares, summed from the forces the sleeper's contacts exert on the
  // particles, make the load the engine reports on the sleeper, to rounding.
  for (const LateralSample& s : r.curve) {
    const double scale = std::abs(s.base) + std::abs(s.cribs) + std::abs(s.shoulder) + std::abs(s.top) + 1e-9;
    CHECK(s.base + s.cribs + s.shoulder + s.top == Approx(s.lateral_force).margin(1e-9 * scale));
  }

  // It rises: the first sample is well below the plateau. It levels off: the last two fifths of the push
  // agree within 15% of the plateau.
  const std::size_t n = r.curve.size(), fifth = n / 5;
  auto mean_force = [&](std::size_t from, std::size_t to) {
    double sum = 0.0;
    for (std::size_t k = from; k < to; ++k) sum += r.curve[k].lateral_force;
    return sum / static_cast<double>(to - from);
  };
  CHECK(r.plateau > 0.0);
  CHECK(r.curve.front().lateral_force < 0.8 * r.plateau);
  CHECK(std::abs(mean_force(n - fifth, n) - mean_force(n - 2 * fifth, n - fifth)) < 0.15 * r.plateau);
  // The sleeper's base carries part of it, and so does the shoulder it is pushed into.
  CHECK(r.curve.back().base > 0.0);
  CHECK(r.curve.back().shoulder > 0.0);
  REQUIRE(r.readings.size() == 2);
  CHECK(r.readings[1].displacement == 0.002);
  CHECK(r.readings[1].samples >= 3);
  CHECK(r.density.whole_bed > 1000.0);
  CHECK(r.density.whole_bed < 2600.0);
}

TEST_CASE("a tiny bed in a periodic cell has no end walls, holds its sleeper up and resists the push",
          "[lateral][periodic][slow]") {
  LateralTest t = tiny_bed();
  t.bed.ends = CellEnds::Periodic;
  t.bed.sleeper_spacing = 0.16;
  t.push.distance = 0.002;
  t.push.sample_interval = 0.00005;
  t.push.readings = {0.001, 0.002};
  const Scene scene = lateral_scene(t);
  REQUIRE(scene.walls.size() == 4);  // subgrade, two side moulds, the sleeper: no end planes
  CHECK(lateral_sleeper_wall(t, 0) == 3);
  CHECK(scene.domain.periodic_axis == 1);
  CHECK(scene.domain.period() == Approx(0.16));
  const LateralResult r = run_lateral_test(t);
  INFO("bodies " << r.body_count << ", bed density " << r.density.whole_bed << " kg/m^3, plateau " << r.plateau);
  REQUIRE(r.body_count > 200);
  // Statics, as in the mirrored cell: the bed carries the sleeper's weight (3 kg x 9.81 = 29.43 N).
  CHECK(r.sleeper_load[0] == Approx(t.sleeper.mass * 9.81).epsilon(0.05));
  // Stones pass through the cell's ends rather than stand against them: none is lost that way.
  for (const ParticleSnapshot& snap : r.snapshots) {
    for (std::size_t b = 0; b < snap.particles.size(); ++b) {
      if (snap.particles.active[b]) CHECK(std::abs(snap.particles.position[b].y()) < 0.08 + 0.01);
    }
  }
  CHECK(r.plateau > 0.0);
  CHECK(r.curve.front().lateral_force < 0.8 * r.plateau);
  CHECK(r.curve.back().cribs != 0.0);
}

TEST_CASE("a lateral test stopped and resumed from its checkpoint gives the same curve, bit for bit",
          "[lateral][slow]") {
  LateralTest t = tiny_bed();
  t.push.distance = 0.004;
  t.push.readings = {0.002};
  const LateralResult whole = run_lateral_test(t);

  const auto file = scratch_file("lateral.ckpt");
  LateralTest interrupted = t;
  interrupted.checkpoint_file = file.string();
  interrupted.checkpoint_interval = 0.0;  // at every stretch
  interrupted.checkpoint_key = "tiny";
  std::atomic<bool> stop{false};
  interrupted.stop = &stop;
  int pushes = 0;
  CHECK_THROWS_AS(run_lateral_test(interrupted, [&](LateralPhase phase, const Simulation&) {
                    if (phase == LateralPhase::Push && ++pushes == 30) stop = true;
                  }),
                  RunCancelled);
  REQUIRE(std::filesystem::exists(file));
  interrupted.stop = nullptr;
  const LateralResult resumed = run_lateral_test(interrupted);
  CHECK(resumed.checkpoint_resumes == 1);
  REQUIRE(resumed.curve.size() == whole.curve.size());
  for (std::size_t k = 0; k < whole.curve.size(); ++k) {
    CHECK(resumed.curve[k].lateral_force == whole.curve[k].lateral_force);
    CHECK(resumed.curve[k].displacement == whole.curve[k].displacement);
  }
  CHECK(resumed.steps == whole.steps);
  CHECK_FALSE(std::filesystem::exists(file));
}


TEST_CASE("a force-controlled push holds below the bed's resistance and moves the sleeper once past it",
          "[lateral][slow]") {
  // The reference: the resistance under displacement control (about 40 N for this bed at seed 1).
  LateralTest moved = tiny_bed();
  moved.push.distance = 0.002;
  moved.push.readings = {0.002};
  const double resistance = run_lateral_test(moved).plateau;
  REQUIRE(resistance > 10.0);

  // A jack's load rising at 100 N/s: quasi-statically the sleeper stays put while the load is below the
  // resistance, and moves once the load passes it (a 3 kg sleeper under a few newtons of excess covers 1 mm in
  // some 50 ms, while the load rises 5 N).
  LateralTest ramp = moved;
  ramp.push.control = PushControl::Force;
  ramp.push.load_rate = 100.0;
  const LateralResult r = run_lateral_test(ramp);
  REQUIRE(r.curve.size() >= 10);
  const LateralSample* at_1mm = nullptr;
  for (const LateralSample& s : r.curve) {
    if (s.applied_load < 0.5 * resistance) CHECK(s.displacement < 2e-4);
    if (!at_1mm && s.displacement >= 0.001) at_1mm = &s;
  }
  REQUIRE(at_1mm != nullptr);
  INFO("displacement-control plateau " << resistance << " N, load at 1 mm " << at_1mm->applied_load << " N");
  CHECK(at_1mm->applied_load > 0.7 * resistance);
  CHECK(at_1mm->applied_load < 1.6 * resistance);
  CHECK(r.curve.back().displacement >= 0.002 * 0.9);
  // Running away, the sleeper is still sampled every sample_interval of displacement (the looks shorten with
  // its speed), so the last fifth of the push, where the plateau is read, holds samples.
  double widest = 0.0;
  for (std::size_t k = 1; k < r.curve.size(); ++k)
    widest = std::max(widest, r.curve[k].displacement - r.curve[k - 1].displacement);
  INFO("widest gap between samples " << widest * 1e3 << " mm");
  CHECK(widest < 1.5 * ramp.push.sample_interval);

  // Load steps held below the resistance: the sleeper barely moves, and the push ends after the last hold.
  LateralTest steps = moved;
  steps.push.control = PushControl::Force;
  steps.push.load_steps = {0.25 * resistance, 0.5 * resistance};
  steps.push.step_hold = 0.05;
  const LateralResult held = run_lateral_test(steps);
  REQUIRE_FALSE(held.curve.empty());
  CHECK(held.curve.back().displacement < 2e-4);
  CHECK(held.curve.back().time - held.push_start_time == Approx(0.1).margin(0.011));
  CHECK(held.curve.back().applied_load == Approx(0.5 * resistance).epsilon(1e-9));
}

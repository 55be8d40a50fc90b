// The scaled repose test: a cylinder of about five particle sizes, about a hundred particles, lifted at
// 0.1 m/s, with the reduced modulus. Checks that the test is reproducible and that its angle responds to
// friction as DEM codes find for spheres and clumps (e.g. Zhou et al. 2002, Powder Technology 125: the
// angle of repose rises with sliding and with rolling friction).
#include <catch2/catch.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "engine/ballast_shapes.hpp"
#include "engine/errors.hpp"
#include "engine/repose_test.hpp"
#include "repose_scenes.hpp"

using namespace ballast::engine;

namespace {

using ballast::test::small_test;

double mean_angle(double static_friction, double rolling_friction, bool clumps) {
  double sum = 0.0;
  for (std::uint64_t seed : {1, 2, 3}) {
    sum += run_repose_test(small_test(static_friction, rolling_friction, seed, clumps)).heap.angle_of_repose_deg;
  }
  return sum / 3.0;
}

}  // namespace

TEST_CASE("a scaled repose test fills, strikes off, lifts, settles and measures a heap", "[repose]") {
  const ReposeTest t = small_test(0.56, 0.27, 1, false);
  const ReposeResult r = run_repose_test(t);
  INFO("heap: " << r.heap.reason);
  REQUIRE(r.heap.heap);
  CHECK(r.static_reached);
  CHECK(r.final_kinetic_energy_per_mass < t.static_kinetic_energy);
  // Tens to a hundred particles: about 0.6 of the cylinder's 0.785 L over a 20 mm stone's 4.2 mL.
  CHECK(r.body_count >= 50);
  CHECK(r.body_count <= 200);
  // The estimate that guards against configs too large to run (0.6 of the volume in spheres of the
  // grading: 125 here) is the fill's count to within a third.
  INFO("filled " << r.fill.particles << ", estimated " << expected_fill_particles(t));
  CHECK(expected_fill_particles(t) == Approx(static_cast<double>(r.fill.particles)).epsilon(0.33));
  CHECK(r.sphere_count == r.body_count);
  // The lift ends when the rim clears the column (at most the height at the lift speed, 1 s) and the
  // heap is lower than the column was.
  CHECK(r.cylinder_clear_time - r.lift_start_time > 0.0);
  CHECK(r.cylinder_clear_time - r.lift_start_time <= t.cylinder_height / t.lift_speed + 0.011);
  CHECK(r.heap.apex_height < t.cylinder_height);
  CHECK(r.heap.apex_height >= 2.0 * r.heap.mean_size);
  CHECK(r.heap.angle_of_repose_deg > 5.0);
  CHECK(r.heap.angle_of_repose_deg < 60.0);
  CHECK(r.heap.heap_bodies + r.heap.stray_bodies == r.body_count);
  CHECK(r.mass == Approx(r.fill.mass).margin(r.fill.mass * 0.5));
  CHECK(r.sphere_steps > static_cast<double>(r.steps));
  REQUIRE(r.snapshots.size() == 3);
  CHECK(r.snapshots[0].label == "filled");
  CHECK(r.snapshots[0].time == r.lift_start_time);
  CHECK(r.snapshots[1].label == "lift");
  CHECK(r.snapshots[1].time > r.lift_start_time);
  CHECK(r.snapshots[1].time < r.cylinder_clear_time);
  CHECK(r.snapshots[2].label == "final");
  CHECK(r.snapshots[2].time == r.simulated_time);
  CHECK(r.snapshots[2].particles.position == r.final_particles.position);
}

TEST_CASE("a repose test keeps snapshots at requested times", "[repose]") {
  ReposeTest t = small_test(0.56, 0.27, 1, false);
  t.snapshot_times = {1.5, 0.5};
  const ReposeResult r = run_repose_test(t);
  REQUIRE(r.snapshots.size() == 5);
  CHECK(r.snapshots[2].label == "t=0.500000");
  CHECK(r.snapshots[2].time >= 0.5);
  CHECK(r.snapshots[3].label == "t=1.500000");
  CHECK(r.snapshots[3].time >= 1.5);
  CHECK(r.snapshots[3].time < 1.5 + 0.25);  // the fill looks at the run at least every batch's fall
}

TEST_CASE("the same repose config and seed give the same heap, on one thread or two", "[repose]") {
  const ReposeTest t = small_test(0.56, 0.27, 7, false);
  ReposeTest two_threads = t;
  two_threads.threads = 2;
  const ReposeResult a = run_repose_test(t), b = run_repose_test(t), c = run_repose_test(two_threads);
  CHECK(a.heap.angle_of_repose_deg == b.heap.angle_of_repose_deg);
  CHECK(a.heap.angle_of_repose_deg == c.heap.angle_of_repose_deg);
  CHECK(a.steps == c.steps);
  REQUIRE(a.final_particles.size() == c.final_particles.size());
  for (std::size_t i = 0; i < a.final_particles.size(); ++i) {
    CHECK(a.final_particles.position[i] == b.final_particles.position[i]);
    CHECK(a.final_particles.position[i] == c.final_particles.position[i]);
  }
}

TEST_CASE("the repose angle rises with static friction (spheres)", "[repose]") {
  // Mean over seeds 1-3 of the scaled test. Spheres at rolling friction 0.1: static friction 0.3 -> 0.9.
  // Measured when written: 15.6 -> 19.5 deg.
  const double low = mean_angle(0.3, 0.1, false), high = mean_angle(0.9, 0.1, false);
  CHECK(high > low + 1.0);
  WARN("static friction 0.3 -> 0.9: " << low << " -> " << high << " deg");
}

TEST_CASE("the repose angle rises with rolling friction (clumps)", "[repose]") {
  // Four-sphere blocky clumps at static friction 0.56: rolling friction 0 -> 0.3; measured 18.4 -> 32.9
  // deg. At 0 the heap is about two stones high, below the rule's "no heap" line in some seeds, so the raw
  // Eq. (2) angle is compared.
  const double none = mean_angle(0.56, 0.0, true), rolling = mean_angle(0.56, 0.3, true);
  CHECK(rolling > none + 1.0);
  WARN("rolling friction 0 -> 0.3: " << none << " -> " << rolling << " deg");
}

TEST_CASE("spheres without rolling friction roll away: no heap, for a stated reason", "[repose]") {
  const ReposeResult r = run_repose_test(small_test(0.3, 0.0, 1, false));
  CHECK_FALSE(r.heap.heap);
  CHECK(r.heap.reason.find("rolled away") != std::string::npos);
  CHECK(r.heap.heap_bodies + r.heap.stray_bodies == r.body_count);
}

TEST_CASE("a repose test with a bad setting is refused by name", "[repose]") {
  ReposeTest t = small_test(0.56, 0.27, 1, false);
  t.lift_speed = 0.0;
  CHECK_THROWS_WITH(run_repose_test(t), Catch::Contains("cylinder/lift_speed"));
  t = small_test(0.56, 0.27, 1, false);
  t.materials.pop_back();
  CHECK_THROWS_WITH(run_repose_test(t), Catch::Contains("materials"));
  // A cylinder that would take millions of particles is refused before anything is allocated.
  t = small_test(0.56, 0.27, 1, false);
  t.cylinder_diameter = 20.0;
  t.cylinder_height = 50.0;
  CHECK_THROWS_WITH(run_repose_test(t), Catch::Contains("max_particles"));
  t.cylinder_diameter = 1e300;
  CHECK_THROWS_WITH(run_repose_test(t), Catch::Contains("max_particles"));
}

TEST_CASE("a repose test stops within a step once its stop flag is set", "[repose]") {
  // The job service cancels a running test from another thread; here the flag is set before the start,
  // so the first step throws and no time is simulated.
  std::atomic<bool> stop{true};
  ReposeTest t = small_test(0.56, 0.27, 1, false);
  t.stop = &stop;
  CHECK_THROWS_AS(run_repose_test(t), RunCancelled);

  // Set from another thread while the fill runs (the whole test takes about 2 s of wall time here).
  std::atomic<bool> later{false};
  t.stop = &later;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    later = true;
  });
  CHECK_THROWS_AS(run_repose_test(t), RunCancelled);
  canceller.join();
}

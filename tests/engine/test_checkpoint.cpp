// Checkpoints: a simulation or a whole repose test stopped and resumed from its saved state takes the very
// steps the uninterrupted run takes. The reference is the uninterrupted run itself, compared bit for bit:
// any state a checkpoint forgot (a contact's tangential spring, the neighbour list's reference positions,
// the fill's random draws) changes the trajectory of a granular pack within a few steps, since such packs
// amplify a difference of one ulp to the size of the particles within a second of simulated time.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/rain_fill.hpp"
#include "engine/repose_test.hpp"
#include "repose_scenes.hpp"
#include "state_checks.hpp"

using namespace ballast::engine;
using namespace ballast::test;

namespace {

// A fill under way: clumps falling in batches onto those at rest, in contact with the floor and the tube.
struct FillUnderWay {
  ReposeTest test = small_test(0.56, 0.27, 2, true);
  Scene scene = repose_scene(test);
  Simulation sim{scene};
  FillUnderWay() {
    RainFill rain(scene, *scene.fill);
    for (int stretch = 0; stretch < 4; ++stretch) rain.advance(sim);
  }
};

// Runs the test, stopping it (as a killed server would) once the simulated time passes `stop_at`; returns
// false if it completed first. The progress callback runs on the stepping thread, so the next step stops.
bool run_until_stopped(const ReposeTest& t, double stop_at) {
  std::atomic<bool> stop{false};
  ReposeTest stopped = t;
  stopped.stop = &stop;
  try {
    run_repose_test(stopped, [&](ReposePhase, const Simulation& sim) {
      if (sim.time() > stop_at) stop = true;
    });
  } catch (const RunCancelled&) {
    return true;
  }
  return false;
}

}  // namespace

TEST_CASE("a simulation loaded from a saved state takes the same steps, to the bit", "[checkpoint]") {
  FillUnderWay a;
  REQUIRE(a.sim.particles().size() > 10);
  REQUIRE(a.sim.contact_count() > 0);
  const std::string state = saved(a.sim);

  Simulation b(a.scene);
  load(b, state);
  CHECK(b.time() == a.sim.time());
  CHECK(b.steps() == a.sim.steps());
  CHECK(same_bodies(b.particles(), a.sim.particles()));

  // Long enough for falling clumps to hit the bed and for the neighbour lists to be rebuilt several times.
  const std::uint64_t rebuilds = a.sim.neighbor_rebuilds();
  a.sim.advance_steps(4000);
  b.advance_steps(4000);
  CHECK(a.sim.neighbor_rebuilds() > rebuilds + 2);
  CHECK(b.neighbor_rebuilds() == a.sim.neighbor_rebuilds());
  CHECK(same_bodies(b.particles(), a.sim.particles()));
  CHECK(b.kinetic_energy() == a.sim.kinetic_energy());
  CHECK(b.contact_count() == a.sim.contact_count());
  CHECK(b.wall_loads()[kReposeCylinderWall].force == a.sim.wall_loads()[kReposeCylinderWall].force);
}

TEST_CASE("a saved state of another scene or a damaged one is refused by name", "[checkpoint]") {
  FillUnderWay a;
  const std::string state = saved(a.sim);

  ReposeTest finer = a.test;
  finer.rayleigh_fraction = 0.1;
  const Scene other = repose_scene(finer);
  Simulation b(other);
  CHECK_THROWS_WITH(load(b, state), Catch::Contains("time step"));

  Simulation c(a.scene);
  CHECK_THROWS_WITH(load(c, state.substr(0, state.size() / 2)), Catch::Contains("damaged"));
  Simulation d(a.scene);
  CHECK_THROWS_WITH(load(d, "not a state at all, but long enough to hold a header's counts"),
                    Catch::Contains("checkpoint"));
}

TEST_CASE("a repose test stopped in its fill, lift or settle resumes from its checkpoint to the same bits",
          "[checkpoint][repose]") {
  ReposeTest t = small_test(0.56, 0.27, 1, true);
  const ReposeResult straight = run_repose_test(t);
  REQUIRE(straight.heap.heap);
  REQUIRE(straight.checkpoint_resumes == 0);
  INFO("fill ends at " << straight.fill_end_time << " s, lift at " << straight.cylinder_clear_time
                       << " s, run at " << straight.simulated_time << " s");
  REQUIRE(straight.simulated_time > straight.cylinder_clear_time + 0.05);

  t.checkpoint_file = scratch_file("repose.checkpoint").string();
  t.checkpoint_interval = 0.0;  // at every stretch, so the stop below loses the least
  t.checkpoint_key = "the small test";
  for (double stop_at :
       {0.5 * straight.fill_end_time, 0.5 * (straight.lift_start_time + straight.cylinder_clear_time),
        straight.cylinder_clear_time + 0.02}) {
    INFO("stopped at " << stop_at << " s");
    REQUIRE(run_until_stopped(t, stop_at));
    REQUIRE(std::filesystem::exists(t.checkpoint_file));
    const ReposeResult resumed = run_repose_test(t);
    CHECK(resumed.checkpoint_resumes == 1);
    CHECK(resumed.heap.angle_of_repose_deg == straight.heap.angle_of_repose_deg);
    CHECK(resumed.steps == straight.steps);
    CHECK(resumed.sphere_steps == straight.sphere_steps);
    CHECK(resumed.cylinder_clear_time == straight.cylinder_clear_time);
    CHECK(resumed.fill.realised_passing_pct == straight.fill.realised_passing_pct);
    CHECK(resumed.struck_off == straight.struck_off);
    CHECK(same_bodies(resumed.final_particles, straight.final_particles));
    REQUIRE(resumed.snapshots.size() == straight.snapshots.size());
    for (std::size_t k = 0; k < straight.snapshots.size(); ++k) {
      CHECK(resumed.snapshots[k].label == straight.snapshots[k].label);
      CHECK(resumed.snapshots[k].time == straight.snapshots[k].time);
    }
    CHECK(resumed.warnings == straight.warnings);
    CHECK(resumed.wall_time >= 0.0);
    CHECK_FALSE(std::filesystem::exists(t.checkpoint_file));  // removed once the run completed
  }
}

TEST_CASE("a checkpoint of another config is set aside and the run starts again", "[checkpoint][repose]") {
  ReposeTest t = small_test(0.56, 0.27, 3, false);
  t.checkpoint_file = scratch_file("other.checkpoint").string();
  t.checkpoint_interval = 0.0;
  t.checkpoint_key = "config A";
  REQUIRE(run_until_stopped(t, 0.3));
  REQUIRE(std::filesystem::exists(t.checkpoint_file));

  ReposeTest other = t;
  other.checkpoint_key = "config B";
  const ReposeResult r = run_repose_test(other);
  CHECK(r.checkpoint_resumes == 0);
  CHECK(std::filesystem::exists(t.checkpoint_file + ".refused"));
  REQUIRE_FALSE(r.warnings.empty());
  CHECK_THAT(r.warnings.front(), Catch::Contains("the config differs") && Catch::Contains("started again"));
  ReposeTest plain = other;
  plain.checkpoint_file.clear();
  CHECK(run_repose_test(plain).heap.angle_of_repose_deg == r.heap.angle_of_repose_deg);

  // A file that is not a checkpoint at all is refused the same way.
  { std::ofstream(t.checkpoint_file) << "garbage"; }
  const ReposeResult g = run_repose_test(other);
  CHECK(g.heap.angle_of_repose_deg == r.heap.angle_of_repose_deg);
  CHECK_THAT(g.warnings.front(), Catch::Contains("was not resumed"));
}

TEST_CASE("a checkpoint damaged on disk is set aside whole, wherever the damage, and the run starts again",
          "[checkpoint][repose]") {
  // A checkpoint of the lift (the protocol's state, the fill's and the simulation's), then one byte flipped
  // in its header, in its middle and in its last byte, and the file cut short: each is refused by its
  // checksum (or its header) before any state is read, and the run gives the angle of a run without one.
  ReposeTest t = small_test(0.56, 0.27, 3, false);
  t.checkpoint_file = scratch_file("damaged.checkpoint").string();
  t.checkpoint_interval = 0.0;
  t.checkpoint_key = "config A";
  REQUIRE(run_until_stopped(t, 0.3));
  std::string good;
  {
    std::ifstream in(t.checkpoint_file, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  REQUIRE(good.size() > 1000);
  ReposeTest plain = t;
  plain.checkpoint_file.clear();
  const double angle = run_repose_test(plain).heap.angle_of_repose_deg;
  for (const std::size_t at : {std::size_t{3}, good.size() / 2, good.size() - 1, std::size_t{0}}) {
    std::string bad = good;
    if (at == 0) {
      bad.resize(good.size() - 100);  // cut short
    } else {
      bad[at] = static_cast<char>(bad[at] ^ 0x10);
    }
    { std::ofstream(t.checkpoint_file, std::ios::binary | std::ios::trunc) << bad; }
    INFO("damaged at byte " << at);
    const ReposeResult r = run_repose_test(t);
    CHECK(r.checkpoint_resumes == 0);
    REQUIRE_FALSE(r.warnings.empty());
    CHECK_THAT(r.warnings.front(), Catch::Contains("was not resumed"));
    if (at == good.size() / 2 || at == good.size() - 1 || at == 0)
      CHECK_THAT(r.warnings.front(), Catch::Contains("checksum"));
    CHECK(r.heap.angle_of_repose_deg == angle);
  }
}

TEST_CASE("a checkpoint that cannot be written costs a warning, not the run", "[checkpoint][repose]") {
  ReposeTest t = small_test(0.56, 0.27, 3, false);
  const ReposeResult straight = run_repose_test(t);
  t.checkpoint_file = (scratch_file("no-such-folder") / "checkpoint.bin").string();
  t.checkpoint_interval = 0.0;
  const ReposeResult r = run_repose_test(t);
  CHECK(r.heap.angle_of_repose_deg == straight.heap.angle_of_repose_deg);
  REQUIRE(r.warnings.size() == straight.warnings.size() + 1);
  CHECK_THAT(r.warnings.front(), Catch::Contains("cannot write") && Catch::Contains("the run went on"));
}

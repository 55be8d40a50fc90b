// The fork-join pool: every chunk of a loop runs exactly once, whatever the split, the help between
// threads, or a thread that is slow; a schedule's split moves away from the loaded side and stays a split.
#include <catch2/catch.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "engine/thread_pool.hpp"

using ballast::engine::ThreadPool;

namespace {

// Runs a loop of `chunks` chunks and returns how often each ran.
std::vector<int> run_counts(ThreadPool& pool, std::size_t chunks, ThreadPool::Schedule* schedule,
                            const std::vector<int>& sleep_us = {}) {
  std::vector<std::atomic<int>> counts(chunks);
  pool.for_each_chunk(chunks, 1 << 20, [&](std::size_t c) {
    counts[c].fetch_add(1);
    if (c < sleep_us.size() && sleep_us[c] > 0) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us[c]));
  }, schedule);
  std::vector<int> out;
  for (auto& c : counts) out.push_back(c.load());
  return out;
}

}  // namespace

TEST_CASE("every chunk of a shared loop runs exactly once", "[thread_pool]") {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads, 0);
    for (std::size_t chunks : {1u, 3u, 4u, 5u, 28u, 1000u}) {
      for (int repeat = 0; repeat < 20; ++repeat) {
        const std::vector<int> counts = run_counts(pool, chunks, nullptr);
        for (std::size_t c = 0; c < chunks; ++c) {
          INFO("threads " << threads << ", chunks " << chunks << ", chunk " << c);
          REQUIRE(counts[c] == 1);
        }
      }
    }
  }
}

TEST_CASE("a schedule's split moves away from the slow side and every chunk still runs once", "[thread_pool]") {
  ThreadPool pool(2, 0);
  ThreadPool::Schedule schedule;
  const std::size_t chunks = 16;
  // The first half of the chunks is slow: the caller (which owns them) is helped, so its block shrinks.
  std::vector<int> sleep_us(chunks, 0);
  for (std::size_t c = 0; c < chunks / 2; ++c) sleep_us[c] = 300;
  for (int repeat = 0; repeat < 30; ++repeat) {
    const std::vector<int> counts = run_counts(pool, chunks, &schedule, sleep_us);
    for (std::size_t c = 0; c < chunks; ++c) REQUIRE(counts[c] == 1);
    REQUIRE(schedule.bounds.size() == 3);
    REQUIRE(schedule.bounds.front() == 0);
    REQUIRE(schedule.bounds.back() == chunks);
    REQUIRE(schedule.bounds[1] <= chunks);
  }
  // Even would be 8; the slow half is split between the two threads once the split has settled.
  CHECK(schedule.bounds[1] < 8);
  // A loop that grows or shrinks keeps its boundary (clamped to the new length) and still runs every chunk once.
  for (std::size_t chunks_now : {24u, 5u, 40u}) {
    const std::vector<int> counts = run_counts(pool, chunks_now, &schedule);
    for (std::size_t c = 0; c < chunks_now; ++c) REQUIRE(counts[c] == 1);
    CHECK(schedule.chunks == chunks_now);
    CHECK(schedule.bounds.back() == chunks_now);
    CHECK(schedule.bounds[1] <= chunks_now);
  }
}

namespace {

// A short policy, so that a test sees several periods in a fraction of a second.
ballast::engine::SharingPolicy quick_policy() {
  ballast::engine::SharingPolicy p;
  p.first_period = 20;
  p.max_period = 80;
  p.look_runs = 6;
  p.warm_up_runs = 1;
  return p;
}

// One run of an 8-chunk loop: chunks sleep `any_us` on any thread, and `worker_us` more on a worker.
void sleepy_run(ThreadPool& pool, ThreadPool::Schedule& schedule, int any_us, int worker_us) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::atomic<int>> counts(8);
  pool.for_each_chunk(8, 1 << 20, [&](std::size_t c) {
    counts[c].fetch_add(1);
    const int us = any_us + (std::this_thread::get_id() == caller ? 0 : worker_us);
    if (us > 0) std::this_thread::sleep_for(std::chrono::microseconds(us));
  }, &schedule);
  for (auto& c : counts) REQUIRE(c.load() == 1);
}

// Drives the policy with made-up times: `shared_us` and `alone_us` per chunk of an 8-chunk loop. Returns
// the way each run was taken.
std::string drive(ballast::engine::SharingState& s, const ballast::engine::SharingPolicy& p, int runs,
                  double shared_us, double alone_us) {
  std::string ways;
  for (int r = 0; r < runs; ++r) {
    const bool shared = s.start_run(p);
    ways += shared ? 'S' : 'A';
    s.end_run(p, shared, 8, 8e-6 * (shared ? shared_us : alone_us));
  }
  return ways;
}

}  // namespace

TEST_CASE("the sharing policy keeps the faster way, looks at the other less often each time it loses", "[thread_pool]") {
  const ballast::engine::SharingPolicy p = quick_policy();  // periods 20, 40, 80; looks of 6
  ballast::engine::SharingState s;
  // Sharing twice as fast: 20 shared, a look of 6 alone, then 40 and 80 shared with looks between.
  CHECK(drive(s, p, 152, 1.0, 2.0) ==
        std::string(20, 'S') + std::string(6, 'A') + std::string(40, 'S') + std::string(6, 'A') +
            std::string(80, 'S'));
  CHECK(s.shared);
  // Now sharing is four times slower (more threads than cores). The look that comes at once is judged
  // against the period's last shared runs, still fast, so the loop stays shared for another 80 runs; their
  // end is slow, and the look after them takes the loop alone.
  CHECK(drive(s, p, 6 + 80 + 6, 4.0, 1.0) == std::string(6, 'A') + std::string(80, 'S') + std::string(6, 'A'));
  CHECK_FALSE(s.shared);
  CHECK(s.shared_looks == 0);
  // Alone, it looks at sharing after 20 runs again, and 40, and then every 80 (the longest period). Each
  // look at sharing is counted: the pool's splits start again from even at it.
  CHECK(drive(s, p, 20 + 6 + 40 + 6, 4.0, 1.0) ==
        std::string(20, 'A') + std::string(6, 'S') + std::string(40, 'A') + std::string(6, 'S'));
  CHECK_FALSE(s.shared);
  CHECK(s.shared_looks == 2);
  // A look that finds sharing faster, but not by 10% (switch_below 0.9), changes nothing.
  drive(s, p, 80 + 6, 0.95, 1.0);
  CHECK_FALSE(s.shared);
  // A clear gain brings sharing back at the end of the next look.
  CHECK(drive(s, p, 80 + 6, 0.5, 1.0) == std::string(80, 'A') + std::string(6, 'S'));
  CHECK(s.shared);
  CHECK(s.shared_looks == 4);
  CHECK(drive(s, p, 20, 0.5, 1.0) == std::string(20, 'S'));
  CHECK(s.alone_runs + s.shared_runs == 152 + 92 + 72 + 86 + 86 + 20);
}

TEST_CASE("a loop that sharing slows runs on the caller alone", "[thread_pool]") {
  ThreadPool pool(2, 0, quick_policy());
  ThreadPool::Schedule schedule;
  // A worker's chunk takes 2 ms and the caller's nothing (a stand-in for a worker that waits for a core):
  // alone, a run takes microseconds, on any machine and under any load.
  for (int run = 0; run < 200; ++run) sleepy_run(pool, schedule, 0, 2000);
  CHECK_FALSE(pool.sharing_state().shared);
  // The first period (20 runs) and the looks (6 runs each) are all it shared.
  CHECK(pool.sharing_state().shared_runs < 60);
  CHECK(pool.sharing_state().alone_runs > 140);
}

TEST_CASE("a sharing policy whose looks time nothing is refused", "[thread_pool]") {
  ballast::engine::SharingPolicy p = quick_policy();
  p.warm_up_runs = p.look_runs;
  CHECK_THROWS_AS(ThreadPool(2, 0, p), std::invalid_argument);
  p = quick_policy();
  p.first_period = 2;  // shorter than a look
  CHECK_THROWS_AS(ThreadPool(2, 0, p), std::invalid_argument);
  p = quick_policy();
  p.max_period = 4000000000u;  // doubling would wrap
  CHECK_THROWS_AS(ThreadPool(2, 0, p), std::invalid_argument);
  for (double bad : {0.0, -1.0, 1.5, std::nan("")}) {
    p = quick_policy();
    p.switch_below = bad;
    CHECK_THROWS_AS(ThreadPool(2, 0, p), std::invalid_argument);
  }
}

// The fork-join pool: every chunk of a loop runs exactly once, whatever the split, the help between
// threads, or a thread that is slow; a schedule's split moves away from the loaded side and stays a split.
#include <catch2/catch.hpp>
#include <atomic>
#include <chrono>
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

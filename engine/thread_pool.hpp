#pragma once
/// A fork-join pool for the engine's chunked loops. Each thread owns a contiguous block of a loop's chunks,
/// and a loop run again with the same Schedule splits the same way, so the bodies and pairs a thread moved
/// in one pass are the ones it touches in the next and their cache lines stay on its core. (Between the two
/// cores of the machine this was built on, a cache line takes 60-440 ns to move: a chunk of 32 bodies and
/// their pairs is some 300 lines, so data that changes hands every step costs more than it saves.)
/// The split is balanced by time: each thread times its own block, and a boundary moves one chunk toward
/// where the threads would finish together, once the smoothed times say it should. A thread that has
/// finished helps with another's block only when that block has made no progress for a while (its owner
/// descheduled on a shared machine), from the block's back end, so a stalled thread delays a loop by at
/// most that while. Waiting threads poll briefly before sleeping on a futex rather than spinning as
/// OpenMP's default barrier does. A loop that sharing makes slower (more threads than cores) runs on the
/// caller alone until a later look finds that sharing pays again (SharingPolicy).
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

#include "engine/sharing_policy.hpp"

namespace ballast::engine {

class ThreadPool {
 public:
  /// Loops with fewer chunks run on the calling thread alone: waking workers costs more than they save.
  static constexpr std::size_t kMinChunksToShare = 4;
  /// Nor, by default, are loops over fewer items (spheres or pairs). Measured with ballast_bench_lift's rain
  /// fill of the full-size repose cylinder on two threads (7.2-7.3 s at 128, 7.3-7.5 s at 64 and 256,
  /// 7.8-7.9 s at 512, 8.4 s when every loop is shared; 9.5-9.7 s on one thread).
  static constexpr std::size_t kDefaultMinItemsToShare = 128;

  /// A pool of `threads` threads in all: the caller of for_each_chunk plus threads - 1 workers.
  /// Loops over fewer than `min_items_to_share` items run on the caller alone.
  explicit ThreadPool(int threads, std::size_t min_items_to_share = kDefaultMinItemsToShare,
                      SharingPolicy sharing = {});
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Where the blocks of a loop split, kept by the caller between runs of loops over the same chunks.
  struct Schedule {
    std::size_t chunks = 0;             ///< the loop length the split is for; another length starts even
    std::vector<std::uint32_t> bounds;  ///< thread t owns chunks [bounds[t], bounds[t + 1])
    std::vector<double> chunk_seconds;  ///< smoothed time per chunk of thread t's block; 0 before it is known
    std::uint32_t look = 0;  ///< SharingState::shared_looks when the split was last balanced from scratch
    std::uint32_t settling_runs = 0;  ///< runs left in which the split jumps to its balance at once
  };

  /// The state of the pool's SharingPolicy (for reports and tests).
  const SharingState& sharing_state() const { return sharing_state_; }

  /// Calls body(chunk) once for every chunk in [0, chunks), spread over the pool, and returns when all are
  /// done. Which thread runs a chunk may vary from call to call; callers make each chunk write only its own
  /// slots, so results do not depend on it.
  /// `items` is what the loop works through (spheres, pairs), which says whether sharing it pays.
  /// With a `schedule`, the split is the one it holds (even if it holds none for this length) and is moved
  /// after the run by the help each block needed, and the loop is shared or not as SharingPolicy finds.
  template <class Body>
  void for_each_chunk(std::size_t chunks, std::size_t items, Body&& body, Schedule* schedule = nullptr) {
    if (chunks == 0) return;
    if (workers_.empty() || chunks < kMinChunksToShare || items < min_items_to_share_) {
      for (std::size_t c = 0; c < chunks; ++c) body(c);
      return;
    }
    // A scheduled loop (one of every step's) counts toward the sharing policy's periods and is timed; the
    // others follow the way of the moment.
    const bool shared = schedule ? sharing_state_.start_run(sharing_) : sharing_state_.share_now();
    const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    if (shared) {
      run(chunks, [](void* context, std::size_t c) { (*static_cast<std::remove_reference_t<Body>*>(context))(c); },
          &body, schedule);
    } else {
      for (std::size_t c = 0; c < chunks; ++c) body(c);
    }
    if (schedule) {
      sharing_state_.end_run(sharing_, shared, chunks,
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  }

 private:
  using ChunkFunction = void (*)(void*, std::size_t);
  /// One thread's block of the current loop: the job number (high 24 bits), the block's end and its next
  /// unclaimed chunk (20 bits each), packed so that a thread that wakes late can never claim a chunk of a
  /// loop that has ended. On its own cache line: its owner claims from it without disturbing the others.
  struct alignas(64) Block {
    std::atomic<std::uint64_t> ticket{0};
    // Written by the owner once it has run out of its own chunks, read by the caller after the job.
    std::atomic<std::uint32_t> own_chunks{0};  // chunks of this block its owner ran in the current job
    std::atomic<double> own_seconds{0.0};      // and the time they took
  };
  void run(std::size_t chunks, ChunkFunction function, void* context, Schedule* schedule);
  void rebalance(Schedule& split) const;
  void work_loop(int rank);
  /// Runs chunks of job `job`, first from the thread's own block, then from the others', until none is
  /// left; then counts them done.
  void take_chunks(std::uint64_t job, int rank);

  std::vector<std::thread> workers_;
  std::unique_ptr<Block[]> blocks_;  // one per thread; the caller is rank 0
  ChunkFunction function_ = nullptr;
  void* context_ = nullptr;
  std::size_t min_items_to_share_;  // see kDefaultMinItemsToShare
  SharingPolicy sharing_;
  SharingState sharing_state_;  // touched by the caller of for_each_chunk only
  std::uint32_t job_ = 0;           // number of the last job posted (the caller's copy)
  alignas(64) std::atomic<std::uint32_t> posted_{0};  // job number of the last posted job; workers wait on it
  alignas(64) std::atomic<std::uint32_t> done_{0};    // chunks of the current job finished
  std::atomic<bool> stop_{false};
};

}  // namespace ballast::engine

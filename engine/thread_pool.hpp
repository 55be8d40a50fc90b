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

namespace ballast::engine {

/// Whether a scheduled loop is shared, found by timing it both ways from time to time. Sharing pays only
/// while the pool's threads each have a core: when more threads than cores want to run (two runs of two
/// threads on two cores), a thread waits for a core at every loop's end and sharing makes the loop several
/// times slower than running it on the caller alone. So a loop runs in one way for a period, then briefly
/// the other way, and keeps whichever took less time per chunk; a period that confirms the way it ran
/// doubles the next one. Results never depend on it: a chunk computes the same on any thread.
struct SharingPolicy {
  std::uint32_t first_period = 1000;  ///< runs in one way before the first look at the other
  std::uint32_t max_period = 16000;   ///< the longest period, reached by confirmations
  std::uint32_t look_runs = 24;       ///< runs the other way in a look, and runs of the period timed beside them
  std::uint32_t warm_up_runs = 4;     ///< of a look's runs, the first few are not timed (the data changes core)
  /// The other way is taken only when it is faster than this fraction of the present one's time.
  double switch_below = 0.9;
};

class ThreadPool {
 public:
  /// Loops with fewer chunks run on the calling thread alone: waking workers costs more than they save.
  static constexpr std::size_t kMinChunksToShare = 4;
  /// Nor, by default, are loops over fewer items (spheres or pairs). Measured with ballast_bench_lift's rain
  /// fill of the full-size repose cylinder on two threads (7.2-7.3 s at 128, 7.3-7.5 s at 64 and 256,
  /// 7.8-7.9 s at 512, 8.4 s when every loop is shared; 9.5-9.7 s on one thread).
  static constexpr std::size_t kDefaultMinItemsToShare = 128;

  using SharingPolicy = engine::SharingPolicy;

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
    // SharingPolicy's state.
    bool shared = true;           ///< the way of the present period
    std::uint32_t runs = 0;       ///< runs into the present period and its look
    std::uint32_t period = 0;     ///< the present period's length; 0 before the first run
    double seconds[2] = {0, 0};   ///< time of the timed runs, alone [0] and shared [1]
    double timed_chunks[2] = {0, 0};
    std::uint64_t alone_runs = 0;   ///< runs made on the caller alone by the policy, for reports and tests
    std::uint64_t shared_runs = 0;  ///< and runs shared
  };

  /// SharingPolicy's steps, public for tests: whether the next run of `schedule`'s loop is to be shared,
  /// and, once it has run, how it went (`seconds` for `chunks` chunks) and so what comes next.
  static bool share_next_run(Schedule& schedule, const SharingPolicy& policy);
  static void note_run(Schedule& schedule, const SharingPolicy& policy, bool shared, std::size_t chunks,
                       double seconds);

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
    const ChunkFunction function = [](void* context, std::size_t c) {
      (*static_cast<std::remove_reference_t<Body>*>(context))(c);
    };
    if (!schedule) {
      run(chunks, function, &body, nullptr);
      return;
    }
    const bool shared = share_next_run(*schedule, sharing_);
    const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    if (shared) {
      run(chunks, function, &body, schedule);
    } else {
      for (std::size_t c = 0; c < chunks; ++c) body(c);
    }
    note_run(*schedule, sharing_, shared, chunks,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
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
  std::uint32_t job_ = 0;           // number of the last job posted (the caller's copy)
  alignas(64) std::atomic<std::uint32_t> posted_{0};  // job number of the last posted job; workers wait on it
  alignas(64) std::atomic<std::uint32_t> done_{0};    // chunks of the current job finished
  std::atomic<bool> stop_{false};
};

}  // namespace ballast::engine

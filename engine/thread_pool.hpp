#pragma once
/// A fork-join pool for the engine's chunked loops. Chunks are claimed one at a time, so the calling thread
/// finishes a loop alone when the workers are descheduled (a shared or oversubscribed machine), and waiting
/// threads poll briefly before sleeping on a futex rather than spinning as OpenMP's default barrier does.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <type_traits>
#include <vector>

namespace ballast::engine {

class ThreadPool {
 public:
  /// Loops with fewer chunks run on the calling thread alone: waking workers costs more than they save.
  static constexpr std::size_t kMinChunksToShare = 8;
  /// Nor, by default, are loops over fewer items (spheres or pairs). Measured with ballast_bench_repose (886
  /// spheres, about 5,000 candidate pairs): sharing its loops made two threads 1.5x slower than one (3.32
  /// against 4.55-4.92 M sphere-steps/s), while loops over 20,000-50,000 items gain 1.2-1.7x.
  static constexpr std::size_t kDefaultMinItemsToShare = 8192;

  /// A pool of `threads` threads in all: the caller of for_each_chunk plus threads - 1 workers.
  /// Loops over fewer than `min_items_to_share` items run on the caller alone.
  explicit ThreadPool(int threads, std::size_t min_items_to_share = kDefaultMinItemsToShare);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls body(chunk) once for every chunk in [0, chunks), spread over the pool, and returns when all are
  /// done. Which thread runs a chunk varies from call to call; callers make each chunk write only its own
  /// slots, so results do not depend on it.
  /// `items` is what the loop works through (spheres, pairs), which says whether sharing it pays.
  template <class Body>
  void for_each_chunk(std::size_t chunks, std::size_t items, Body&& body) {
    if (chunks == 0) return;
    if (workers_.empty() || chunks < kMinChunksToShare || items < min_items_to_share_) {
      for (std::size_t c = 0; c < chunks; ++c) body(c);
      return;
    }
    run(chunks, [](void* context, std::size_t c) { (*static_cast<std::remove_reference_t<Body>*>(context))(c); },
        &body);
  }

 private:
  using ChunkFunction = void (*)(void*, std::size_t);
  void run(std::size_t chunks, ChunkFunction function, void* context);
  void work_loop();
  /// Claims and runs chunks of job `job` until none is left or a newer job has been posted.
  void take_chunks(std::uint64_t job);

  std::vector<std::thread> workers_;
  ChunkFunction function_ = nullptr;
  void* context_ = nullptr;
  std::size_t min_items_to_share_;  // see kDefaultMinItemsToShare
  // The job ticket packs the job number (high 24 bits), its chunk count and the next unclaimed chunk
  // (20 bits each), so a worker that wakes late can never claim a chunk of a job that has ended.
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<std::uint32_t> posted_{0};  // job number of the last posted job; workers wait on it
  std::atomic<std::uint32_t> done_{0};    // chunks of the current job finished
  std::atomic<bool> stop_{false};
};

}  // namespace ballast::engine

#pragma once
/// A fork-join pool for the engine's chunked loops. Workers spin briefly and then sleep on a futex, so an
/// oversubscribed machine (several runs sharing few cores) hands the core over instead of burning it in
/// a spin barrier, as OpenMP's default active wait does.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

namespace ballast::engine {

class ThreadPool {
 public:
  /// A pool of `threads` threads in all: the caller of for_each_chunk plus threads - 1 workers.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls body(chunk) once for every chunk in [0, chunks), spread over the pool, and returns when all are
  /// done. Thread t of T takes chunks t, t + T, t + 2T, ...: the same particles stay in the same core's
  /// cache from loop to loop, and dense and sparse regions of a pack are shared evenly; callers make each chunk write only its own slots.
  template <class Body>
  void for_each_chunk(std::size_t chunks, Body&& body) {
    if (chunks == 0) return;
    if (workers_.empty() || chunks == 1) {
      for (std::size_t c = 0; c < chunks; ++c) body(c);
      return;
    }
    run(chunks, [](void* context, std::size_t c) { (*static_cast<Body*>(context))(c); }, &body);
  }

 private:
  using ChunkFunction = void (*)(void*, std::size_t);
  void run(std::size_t chunks, ChunkFunction function, void* context);
  void work_loop(std::size_t thread);
  void take_chunks(std::size_t thread);

  std::vector<std::thread> workers_;
  ChunkFunction function_ = nullptr;
  void* context_ = nullptr;
  std::size_t chunks_ = 0;
  std::atomic<std::uint32_t> generation_{0};
  std::atomic<std::uint32_t> busy_workers_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace ballast::engine

#include "engine/thread_pool.hpp"

namespace ballast::engine {
namespace {

// About 10-50 microseconds of polling before sleeping: long enough to catch the next loop of the same
// step without a system call, short enough not to starve other processes.
constexpr int kSpins = 4000;

template <class T, class Predicate>
void spin_then_wait(const std::atomic<T>& value, Predicate done) {
  for (int k = 0; k < kSpins; ++k) {
    if (done(value.load(std::memory_order_acquire))) return;
  }
  for (;;) {
    const T seen = value.load(std::memory_order_acquire);
    if (done(seen)) return;
    value.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this] { work_loop(); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::take_chunks() {
  for (;;) {
    const std::size_t c = next_chunk_.fetch_add(1, std::memory_order_relaxed);
    if (c >= chunks_) return;
    function_(context_, c);
  }
}

void ThreadPool::run(std::size_t chunks, ChunkFunction function, void* context) {
  function_ = function;
  context_ = context;
  chunks_ = chunks;
  next_chunk_.store(0, std::memory_order_relaxed);
  busy_workers_.store(static_cast<std::uint32_t>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);  // publishes the job to the workers
  generation_.notify_all();
  take_chunks();
  spin_then_wait(busy_workers_, [](std::uint32_t busy) { return busy == 0; });
}

void ThreadPool::work_loop() {
  // Jobs are numbered from 1: a worker that starts late must still take job 1, so it starts from 0 rather
  // than from whatever the counter shows when it first runs.
  std::uint32_t seen = 0;
  for (;;) {
    spin_then_wait(generation_, [seen](std::uint32_t g) { return g != seen; });
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    take_chunks();
    if (busy_workers_.fetch_sub(1, std::memory_order_acq_rel) == 1) busy_workers_.notify_one();
  }
}

}  // namespace ballast::engine

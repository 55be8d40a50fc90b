#include "engine/thread_pool.hpp"

#include <algorithm>

namespace ballast::engine {
namespace {

// Polling before sleeping: the loops of one time step follow each other within microseconds, and waking a
// sleeping thread costs tens of microseconds (more in a virtual machine), so workers poll for roughly
// 50-200 microseconds (a pause is 10-140 cycles depending on the processor) before they sleep; short enough
// not to starve other processes on an oversubscribed machine.
constexpr int kSpins = 20000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

template <class T, class Predicate>
void spin_then_wait(const std::atomic<T>& value, Predicate done) {
  for (int k = 0; k < kSpins; ++k) {
    if (done(value.load(std::memory_order_acquire))) return;
    cpu_relax();
  }
  for (;;) {
    const T seen = value.load(std::memory_order_acquire);
    if (done(seen)) return;
    value.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace

ThreadPool::ThreadPool(int threads) {
  workers_.reserve(static_cast<std::size_t>(std::max(threads - 1, 0)));
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { work_loop(static_cast<std::size_t>(k)); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::take_chunks(std::size_t thread) {
  const std::size_t count = workers_.size() + 1;
  for (std::size_t c = thread; c < chunks_; c += count) function_(context_, c);
}

void ThreadPool::run(std::size_t chunks, ChunkFunction function, void* context) {
  function_ = function;
  context_ = context;
  chunks_ = chunks;
  busy_workers_.store(static_cast<std::uint32_t>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);  // publishes the job to the workers
  generation_.notify_all();
  take_chunks(0);
  spin_then_wait(busy_workers_, [](std::uint32_t busy) { return busy == 0; });
}

void ThreadPool::work_loop(std::size_t thread) {
  // Jobs are numbered from 1: a worker that starts late must still take job 1, so it starts from 0 rather
  // than from whatever the counter shows when it first runs.
  std::uint32_t seen = 0;
  for (;;) {
    spin_then_wait(generation_, [seen](std::uint32_t g) { return g != seen; });
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    take_chunks(thread);
    if (busy_workers_.fetch_sub(1, std::memory_order_acq_rel) == 1) busy_workers_.notify_one();
  }
}

}  // namespace ballast::engine

#include "engine/thread_pool.hpp"

#include <stdexcept>

namespace ballast::engine {
namespace {

// Polling before sleeping: the loops of one time step follow each other within microseconds, and waking a
// sleeping thread costs tens of microseconds (more in a virtual machine), so a waiting thread polls for
// roughly 50-200 microseconds (a pause is 10-140 cycles depending on the processor) before it sleeps.
constexpr int kSpins = 20000;
constexpr std::uint64_t kFieldBits = 20;
constexpr std::uint64_t kFieldMask = (std::uint64_t{1} << kFieldBits) - 1;
constexpr std::uint64_t kJobMask = (std::uint64_t{1} << 24) - 1;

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

std::uint64_t job_of(std::uint64_t ticket) { return ticket >> (2 * kFieldBits); }
std::uint64_t chunks_of(std::uint64_t ticket) { return (ticket >> kFieldBits) & kFieldMask; }
std::uint64_t next_of(std::uint64_t ticket) { return ticket & kFieldMask; }

}  // namespace

ThreadPool::ThreadPool(int threads, std::size_t min_items_to_share) : min_items_to_share_(min_items_to_share) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this] { work_loop(); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_release);
  posted_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::take_chunks(std::uint64_t job) {
  std::uint64_t ticket = ticket_.load(std::memory_order_acquire);
  for (;;) {
    if (job_of(ticket) != job || next_of(ticket) >= chunks_of(ticket)) return;
    if (!ticket_.compare_exchange_weak(ticket, ticket + 1, std::memory_order_acq_rel, std::memory_order_acquire))
      continue;
    // The job cannot end while this chunk is claimed and not done, so function_ and context_ are its own.
    function_(context_, static_cast<std::size_t>(next_of(ticket)));
    const std::uint32_t finished = done_.fetch_add(1, std::memory_order_acq_rel) + 1;
    if (finished == chunks_of(ticket)) done_.notify_all();
    ticket = ticket_.load(std::memory_order_acquire);
  }
}

void ThreadPool::run(std::size_t chunks, ChunkFunction function, void* context) {
  if (chunks > kFieldMask) throw std::length_error("ThreadPool: too many chunks in one loop");
  function_ = function;
  context_ = context;
  done_.store(0, std::memory_order_relaxed);
  const std::uint64_t job = (job_of(ticket_.load(std::memory_order_relaxed)) + 1) & kJobMask;
  ticket_.store((job << (2 * kFieldBits)) | (static_cast<std::uint64_t>(chunks) << kFieldBits),
                std::memory_order_release);
  posted_.store(static_cast<std::uint32_t>(job), std::memory_order_release);
  posted_.notify_all();
  take_chunks(job);
  spin_then_wait(done_, [chunks](std::uint32_t finished) { return finished == chunks; });
}

void ThreadPool::work_loop() {
  std::uint32_t seen = 0;  // jobs are numbered from 1
  for (;;) {
    spin_then_wait(posted_, [seen](std::uint32_t posted) { return posted != seen; });
    seen = posted_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    take_chunks(seen);
  }
}

}  // namespace ballast::engine

#include "engine/thread_pool.hpp"

#include <algorithm>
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
std::uint64_t end_of(std::uint64_t ticket) { return (ticket >> kFieldBits) & kFieldMask; }
std::uint64_t next_of(std::uint64_t ticket) { return ticket & kFieldMask; }

}  // namespace

ThreadPool::ThreadPool(int threads, std::size_t min_items_to_share)
    : blocks_(std::make_unique<Block[]>(static_cast<std::size_t>(std::max(threads, 1)))),
      min_items_to_share_(min_items_to_share) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { work_loop(k); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_release);
  posted_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::take_chunks(std::uint64_t job, int rank) {
  const int count = threads();
  std::uint32_t finished = 0;
  for (int k = 0; k < count; ++k) {
    Block& block = blocks_[static_cast<std::size_t>((rank + k) % count)];
    const bool own = k == 0;
    std::uint32_t helped = 0;
    std::uint64_t ticket = block.ticket.load(std::memory_order_acquire);
    for (;;) {
      if (job_of(ticket) != job || next_of(ticket) >= end_of(ticket)) break;
      // The owner takes its block's chunks from the front, helpers from the back, so a helper takes the
      // chunks the owner would have reached last and the two meet once.
      const std::uint64_t claimed = own ? ticket + 1 : ticket - (std::uint64_t{1} << kFieldBits);
      if (!block.ticket.compare_exchange_weak(ticket, claimed, std::memory_order_acq_rel, std::memory_order_acquire))
        continue;
      const std::uint64_t chunk = own ? next_of(ticket) : end_of(ticket) - 1;
      // The job cannot end while this chunk is claimed and not counted, so function_ and context_ are its own.
      function_(context_, static_cast<std::size_t>(chunk));
      ++finished;
      helped += own ? 0 : 1;
      ticket = block.ticket.load(std::memory_order_acquire);
    }
    if (helped > 0) block.helped.fetch_add(helped, std::memory_order_relaxed);  // published by done_ below
  }
  if (finished > 0) {
    done_.fetch_add(finished, std::memory_order_acq_rel);
    done_.notify_all();
  }
}

void ThreadPool::run(std::size_t chunks, ChunkFunction function, void* context, Schedule* schedule) {
  if (chunks > kFieldMask) throw std::length_error("ThreadPool: too many chunks in one loop");
  const std::size_t count = static_cast<std::size_t>(threads());
  Schedule even;
  Schedule& split = schedule ? *schedule : even;
  if (split.bounds.size() != count + 1) {
    // Even blocks in chunk order: thread t owns [t C / T, (t + 1) C / T).
    split.bounds.resize(count + 1);
    for (std::size_t t = 0; t <= count; ++t) split.bounds[t] = static_cast<std::uint32_t>(chunks * t / count);
  } else if (split.chunks != chunks) {
    // The loop has grown or shrunk (bodies added or a rebuild): the boundaries stay where the work put them,
    // within the new length, and the last block takes or gives the difference. Resetting to even would
    // throw away the balance found so far (a rain fill adds bodies every few hundred steps).
    for (std::size_t t = 1; t < count; ++t) split.bounds[t] = std::min<std::uint32_t>(split.bounds[t], static_cast<std::uint32_t>(chunks));
    split.bounds[count] = static_cast<std::uint32_t>(chunks);
  }
  split.chunks = chunks;
  function_ = function;
  context_ = context;
  done_.store(0, std::memory_order_relaxed);
  job_ = (job_ + 1) & static_cast<std::uint32_t>(kJobMask);
  const std::uint64_t job = job_;
  for (std::size_t t = 0; t < count; ++t) {
    blocks_[t].helped.store(0, std::memory_order_relaxed);
    const std::uint64_t begin = split.bounds[t], end = split.bounds[t + 1];
    blocks_[t].ticket.store((job << (2 * kFieldBits)) | (end << kFieldBits) | begin, std::memory_order_release);
  }
  posted_.store(static_cast<std::uint32_t>(job), std::memory_order_release);
  posted_.notify_all();
  take_chunks(job, 0);
  spin_then_wait(done_, [chunks](std::uint32_t finished) { return finished == chunks; });

  // Move each boundary by half the difference in help its two sides needed: a block that others helped
  // with gives them chunks next time. Halving damps the swing from one run's timing.
  for (std::size_t t = 1; t < count; ++t) {
    const auto before = static_cast<std::int64_t>(blocks_[t - 1].helped.load(std::memory_order_relaxed));
    const auto after = static_cast<std::int64_t>(blocks_[t].helped.load(std::memory_order_relaxed));
    const std::int64_t moved = static_cast<std::int64_t>(split.bounds[t]) + (after - before) / 2;
    split.bounds[t] = static_cast<std::uint32_t>(
        std::clamp<std::int64_t>(moved, split.bounds[t - 1], split.bounds[t + 1]));
  }
}

void ThreadPool::work_loop(int rank) {
  std::uint32_t seen = 0;  // jobs are numbered from 1
  for (;;) {
    spin_then_wait(posted_, [seen](std::uint32_t posted) { return posted != seen; });
    seen = posted_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    take_chunks(seen, rank);
  }
}

}  // namespace ballast::engine

#include "engine/thread_pool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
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
// A block whose owner has not claimed a chunk for this many of the helper's own chunk times (and at least
// kMinStall) is taken to be stalled: its owner was descheduled, or its chunks are far slower than the split
// expects. Chunks of the engine's loops take a few microseconds; a descheduled thread loses a millisecond.
constexpr int kStallChunks = 4;
constexpr std::chrono::microseconds kMinStall{10};
// Pauses between two looks at a block being watched (some 0.5-2 us, well under kMinStall).
constexpr int kWatchPauses = 64;
// The weight of the newest time in the smoothed time per chunk, and how far (in chunks) the even point may
// lie from a boundary before the boundary moves.
constexpr double kSmoothing = 0.2;
constexpr double kBalanceSlack = 0.75;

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

ThreadPool::ThreadPool(int threads, std::size_t min_items_to_share, SharingPolicy sharing)
    : blocks_(std::make_unique<Block[]>(static_cast<std::size_t>(std::max(threads, 1)))),
      min_items_to_share_(min_items_to_share),
      sharing_(sharing) {
  if (sharing_.look_runs <= sharing_.warm_up_runs || sharing_.first_period < sharing_.look_runs ||
      sharing_.max_period < sharing_.first_period || sharing_.max_period > (1u << 30)) {
    throw std::invalid_argument("ThreadPool: a sharing look must time some runs and fit in a period of at most 2^30");
  }
  if (!(sharing_.switch_below > 0.0 && sharing_.switch_below <= 1.0)) {
    throw std::invalid_argument("ThreadPool: sharing switch_below must be in (0, 1]");
  }
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { work_loop(k); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_release);
  posted_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::take_chunks(std::uint64_t job, int rank) {
  using Clock = std::chrono::steady_clock;
  const int count = threads();
  std::uint32_t finished = 0;
  // Own block first, from the front, timed for the balance.
  Block& own = blocks_[static_cast<std::size_t>(rank)];
  const Clock::time_point start = Clock::now();
  std::uint32_t own_chunks = 0;
  std::uint64_t ticket = own.ticket.load(std::memory_order_acquire);
  while (job_of(ticket) == job && next_of(ticket) < end_of(ticket)) {
    if (!own.ticket.compare_exchange_weak(ticket, ticket + 1, std::memory_order_acq_rel, std::memory_order_acquire))
      continue;
    // The job cannot end while this chunk is claimed and not counted, so function_ and context_ are its own.
    function_(context_, static_cast<std::size_t>(next_of(ticket)));
    ++own_chunks;
    ticket = own.ticket.load(std::memory_order_acquire);
  }
  const Clock::time_point own_end = Clock::now();
  own.own_chunks.store(own_chunks, std::memory_order_relaxed);  // published by done_ below
  own.own_seconds.store(std::chrono::duration<double>(own_end - start).count(), std::memory_order_relaxed);
  finished += own_chunks;

  // Then watch the others' blocks, and take a chunk from the back of one that has not moved for a stall
  // time: several of this thread's own chunk times, and never under kMinStall.
  const Clock::duration per_chunk = own_chunks > 0 ? (own_end - start) / own_chunks : Clock::duration::zero();
  const Clock::duration stall = std::max<Clock::duration>(kStallChunks * per_chunk, kMinStall);
  for (int k = 1; k < count; ++k) {
    Block& block = blocks_[static_cast<std::size_t>((rank + k) % count)];
    std::uint64_t seen = block.ticket.load(std::memory_order_acquire);
    Clock::time_point seen_at = Clock::now();
    for (;;) {
      ticket = block.ticket.load(std::memory_order_acquire);
      if (job_of(ticket) != job || next_of(ticket) >= end_of(ticket)) break;
      const Clock::time_point now = Clock::now();
      if (ticket != seen) {
        seen = ticket;
        seen_at = now;
      }
      if (now - seen_at < stall) {
        // Look again in a while: each look takes the line from the owner, whose next claim must fetch it.
        for (int k = 0; k < kWatchPauses; ++k) cpu_relax();
        continue;
      }
      // The owner takes its block's chunks from the front, a helper from the back, so the two meet once.
      const std::uint64_t claimed = ticket - (std::uint64_t{1} << kFieldBits);
      if (!block.ticket.compare_exchange_weak(ticket, claimed, std::memory_order_acq_rel, std::memory_order_acquire))
        continue;
      function_(context_, static_cast<std::size_t>(end_of(ticket) - 1));
      ++finished;
      seen = block.ticket.load(std::memory_order_acquire);
      seen_at = Clock::now();
    }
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
  if (schedule && schedule->look != sharing_state_.shared_looks) {
    // A look at sharing after a period alone: the times the split was balanced by are those of another
    // state of the machine (a worker that waited for a core may have been left a single chunk). Start even,
    // and let the first runs move the split to its balance at once.
    schedule->look = sharing_state_.shared_looks;
    schedule->settling_runs = sharing_.warm_up_runs;
    schedule->chunk_seconds.clear();
    for (std::size_t t = 0; t <= count; ++t) split.bounds[t] = static_cast<std::uint32_t>(chunks * t / count);
  }
  function_ = function;
  context_ = context;
  done_.store(0, std::memory_order_relaxed);
  job_ = (job_ + 1) & static_cast<std::uint32_t>(kJobMask);
  const std::uint64_t job = job_;
  for (std::size_t t = 0; t < count; ++t) {
    blocks_[t].own_chunks.store(0, std::memory_order_relaxed);
    blocks_[t].own_seconds.store(0.0, std::memory_order_relaxed);
    const std::uint64_t begin = split.bounds[t], end = split.bounds[t + 1];
    blocks_[t].ticket.store((job << (2 * kFieldBits)) | (end << kFieldBits) | begin, std::memory_order_release);
  }
  posted_.store(static_cast<std::uint32_t>(job), std::memory_order_release);
  posted_.notify_all();
  take_chunks(job, 0);
  spin_then_wait(done_, [chunks](std::uint32_t finished) { return finished == chunks; });

  if (schedule) rebalance(split);
}

// Each thread's block is taken to cost its smoothed time per chunk throughout; a boundary moves one chunk
// at a time toward the point that splits the total evenly, and only when that point is more than
// kBalanceSlack chunks away, so timing noise does not hand chunks (and their cache lines) back and forth.
void ThreadPool::rebalance(Schedule& split) const {
  const std::size_t count = split.bounds.size() - 1;
  split.chunk_seconds.resize(count, 0.0);
  for (std::size_t t = 0; t < count; ++t) {
    const std::uint32_t ran = blocks_[t].own_chunks.load(std::memory_order_relaxed);
    if (ran == 0) continue;
    const double per_chunk = blocks_[t].own_seconds.load(std::memory_order_relaxed) / ran;
    double& smoothed = split.chunk_seconds[t];
    smoothed = smoothed > 0.0 ? smoothed + kSmoothing * (per_chunk - smoothed) : per_chunk;
  }
  double total = 0.0;
  for (std::size_t t = 0; t < count; ++t) {
    if (split.chunk_seconds[t] <= 0.0 && split.bounds[t + 1] > split.bounds[t]) return;  // not yet known
    total += split.chunk_seconds[t] * (split.bounds[t + 1] - split.bounds[t]);
  }
  if (total <= 0.0) return;
  // Where the cost reaches k / count of the total, in chunks (fractional), block by block.
  std::vector<double> target(count, 0.0);
  double reached = 0.0;
  std::size_t k = 1;
  for (std::size_t t = 0; t < count && k < count; ++t) {
    const double length = split.bounds[t + 1] - split.bounds[t];
    const double cost = split.chunk_seconds[t] * length;
    while (k < count && reached + cost >= total * k / count) {
      const double into = cost > 0.0 ? (total * k / count - reached) / split.chunk_seconds[t] : 0.0;
      target[k++] = split.bounds[t] + into;
    }
    reached += cost;
  }
  for (; k < count; ++k) target[k] = split.bounds[count];
  std::vector<std::uint32_t> moved = split.bounds;
  if (split.settling_runs > 0) {
    // Settling after a fresh start: straight to the balance these times give.
    --split.settling_runs;
    for (std::size_t b = 1; b < count; ++b) {
      moved[b] = std::clamp(static_cast<std::uint32_t>(std::lround(target[b])), moved[b - 1], split.bounds[count]);
    }
    split.bounds = moved;
    return;
  }
  for (std::size_t b = 1; b < count; ++b) {
    if (target[b] > split.bounds[b] + kBalanceSlack) moved[b] = split.bounds[b] + 1;
    if (target[b] < split.bounds[b] - kBalanceSlack) moved[b] = split.bounds[b] - 1;
    moved[b] = std::clamp(moved[b], moved[b - 1], split.bounds[b + 1]);
  }
  split.bounds = moved;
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

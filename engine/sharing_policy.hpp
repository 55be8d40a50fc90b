#pragma once
/// When the engine's thread pool shares its loops among its threads and when it runs them on the caller
/// alone: the policy (settings, kept in a Scene) and its state (kept by the pool).
#include <cstddef>
#include <cstdint>

namespace ballast::engine {

/// Whether the pool's loops are shared, found by timing them both ways from time to time. Sharing pays only
/// while the pool's threads each have a core: when more threads than cores want to run (two runs of two
/// threads on two cores), a thread waits for a core at every loop's end and sharing makes a loop several
/// times slower than running it on the caller alone. So the pool runs its loops one way for a period, then
/// briefly the other way, and keeps whichever took less time per chunk; a period that confirms its way
/// doubles the next one. One way for all of a pool's loops at a time: the loops of a step touch the same
/// data, and a look at one loop shared while the next runs alone would time cache lines changing cores
/// every step. The periods and looks count runs of the loops that have a Schedule (those of every step);
/// the others (the rebuild's) follow the way of the moment. Results never depend on it: a chunk computes
/// the same on any thread.
struct SharingPolicy {
  std::uint32_t first_period = 1000;  ///< scheduled runs one way before the first look at the other
  std::uint32_t max_period = 16000;   ///< the longest period, reached by confirmations
  std::uint32_t look_runs = 24;       ///< runs the other way in a look
  /// Of a look's runs, the first few are not timed (the data changes cores, and the split settles); of a
  /// period's, the last look_runs - warm_up_runs are timed, as many as of the look.
  std::uint32_t warm_up_runs = 4;
  /// The other way is taken only when it is faster than this fraction of the present one's time.
  double switch_below = 0.9;
};

/// Where a pool's SharingPolicy stands.
struct SharingState {
  bool shared = true;           ///< the way of the present period
  std::uint32_t runs = 0;       ///< scheduled runs into the present period and its look
  std::uint32_t period = 0;     ///< the present period's length; 0 before the first run
  double seconds[2] = {0, 0};   ///< time of the timed runs, alone [0] and shared [1]
  double timed_chunks[2] = {0, 0};
  std::uint32_t shared_looks = 0;  ///< looks at sharing begun after a period alone (splits start again at each)
  std::uint64_t alone_runs = 0;    ///< scheduled runs made on the caller alone, for reports and tests
  std::uint64_t shared_runs = 0;   ///< and shared

  /// The way of the next run: the period's, or during a look the other.
  bool share_now() const { return runs < period || period == 0 ? shared : !shared; }
  /// Counts a scheduled run about to start (the first of a period sets it up, the first of a look at
  /// sharing counts it); returns its way.
  bool start_run(const SharingPolicy& policy);
  /// Records how the run went (`seconds` for `chunks` chunks) and, at the end of a look, picks the way.
  void end_run(const SharingPolicy& policy, bool shared, std::size_t chunks, double seconds);
};

}  // namespace ballast::engine

#include "engine/sharing_policy.hpp"

#include <algorithm>

namespace ballast::engine {

// A period of `period` scheduled runs in its way, the last look_runs - warm_up_runs of them timed, then a
// look of look_runs the other way, the first warm_up_runs of them not timed; then the faster way (by time
// per chunk) starts the next period.
bool SharingState::start_run(const SharingPolicy& policy) {
  if (period == 0) period = policy.first_period;
  if (runs == period && !shared) ++shared_looks;  // a look at sharing begins: the splits start again
  return share_now();
}

void SharingState::end_run(const SharingPolicy& policy, bool ran_shared, std::size_t chunks, double elapsed) {
  (ran_shared ? shared_runs : alone_runs) += 1;
  const std::uint32_t run = runs++;
  const bool timed = run < period ? run >= period - (policy.look_runs - policy.warm_up_runs)
                                  : run >= period + policy.warm_up_runs;
  if (timed) {
    seconds[ran_shared] += elapsed;
    timed_chunks[ran_shared] += static_cast<double>(chunks);
  }
  if (runs < period + policy.look_runs) return;
  const double present = seconds[shared] / timed_chunks[shared];
  const double other = seconds[!shared] / timed_chunks[!shared];
  if (other < policy.switch_below * present) {
    shared = !shared;
    period = policy.first_period;
  } else {
    period = std::min(2 * period, policy.max_period);
  }
  runs = 0;
  seconds[0] = seconds[1] = 0.0;
  timed_chunks[0] = timed_chunks[1] = 0.0;
}

}  // namespace ballast::engine

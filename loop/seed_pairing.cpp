#include "loop/seed_pairing.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "stats/hypothesis_tests.hpp"

namespace ballast::loop {

using nlohmann::json;

std::vector<SeedPairing> seed_pairings(const SensitivityPlan& plan, const std::vector<PredictedTest>& tests,
                                       const ObservableSet& observables) {
  // (knob, condition) -> seed -> the observations at the lower and the upper of the two other levels.
  std::map<std::pair<std::size_t, std::size_t>, std::map<std::uint64_t, std::array<const Observations*, 2>>> runs;
  for (std::size_t k = 0; k < tests.size() && k < plan.runs.size(); ++k) {
    if (!tests[k].made) continue;
    const SensitivityRun& run = plan.runs[k];
    // The two other levels are (1, 2), (0, 2) or (0, 1) for a declared level of 0, 1 or 2.
    const std::size_t first = plan.declared_level[run.knob] == 0 ? 1 : 0;
    auto& pair = runs[{run.knob, run.condition}][run.seed];
    pair[run.level == first ? 0 : 1] = &tests[k].observed;
  }
  std::vector<SeedPairing> out;
  for (const auto& [key, by_seed] : runs) {
    for (Observable o = 0; o < observables.size(); ++o) {
      std::vector<double> low, high, difference;
      for (const auto& [seed, pair] : by_seed) {
        if (pair[0] == nullptr || pair[1] == nullptr) continue;
        low.push_back((*pair[0])[o]);
        high.push_back((*pair[1])[o]);
        difference.push_back(high.back() - low.back());
      }
      if (low.size() < 3) continue;
      SeedPairing p;
      p.knob = key.first;
      p.condition = key.second;
      p.observable = o;
      p.pairs = low.size();
      const double v_low = stats::sample_variance(low), v_high = stats::sample_variance(high),
                   v_diff = stats::sample_variance(difference);
      const double sum = v_low + v_high;
      p.variance_ratio = sum > 0.0 ? v_diff / sum : std::numeric_limits<double>::quiet_NaN();
      // cov = (v_low + v_high - v_diff) / 2, from var(H - L) = var H + var L - 2 cov.
      p.correlation = v_low > 0.0 && v_high > 0.0 ? 0.5 * (sum - v_diff) / std::sqrt(v_low * v_high)
                                                  : std::numeric_limits<double>::quiet_NaN();
      out.push_back(p);
    }
  }
  return out;
}

json seed_pairing_json(const std::vector<SeedPairing>& pairings, const SensitivityPlan& plan, const LoopInput& input) {
  const ObservableSet& observables = input.observables;
  const auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json rows = json::array();
  for (const SeedPairing& p : pairings) {
    rows.push_back({{"knob", plan.knobs.at(p.knob).name},
                    {"condition", input.conditions.at(p.condition).name},
                    {"observable", observables.names[p.observable]},
                    {"pairs", p.pairs},
                    {"correlation", number(p.correlation)},
                    {"variance_ratio", number(p.variance_ratio)}});
  }
  json mean = json::object();
  for (Observable o = 0; o < observables.size(); ++o) {
    double sum = 0.0, n = 0.0;
    for (const SeedPairing& p : pairings) {
      if (p.observable != o || !std::isfinite(p.variance_ratio)) continue;
      sum += p.variance_ratio;
      n += 1.0;
    }
    mean[observables.names[o]] = n > 0.0 ? json(sum / n) : json(nullptr);
  }
  return {{"pairings", rows},
          {"mean_variance_ratio", mean},
          {"what", "each knob's sensitivity runs at its two other levels, paired by seed in each condition: the "
                   "variance of the paired differences over the sum of the two levels' variances, what the shared "
                   "seeds leave of the variance of a sensitivity against independent fills (1: nothing cancels, "
                   "0: all); the comparison's noise does not count on it"}};
}

}  // namespace ballast::loop

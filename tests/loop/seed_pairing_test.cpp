// How much the shared seeds cancel, against the variance of a difference of correlated normals: with a
// fill's own luck u (sd 2) in both levels and independent noise e (sd 1) in each, var(y2 - y0) = 2 var e = 2
// against var y0 + var y2 = 2 (4 + 1) = 10, so the shared seeds leave 0.2 of the variance (1 - r, r = 4/5);
// with no shared luck they leave all of it.
#include "loop/seed_pairing.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "stats/random.hpp"

using namespace ballast;
using namespace ballast::loop;

namespace {

// One knob declared at its middle level, run at levels 0 and 2 with seeds 1..n in one condition; each
// run's observations are (level effect + shared * u_seed + e, the same for the second observable).
std::pair<SensitivityPlan, std::vector<PredictedTest>> paired_runs(std::size_t n, double shared, std::uint64_t seed) {
  stats::RandomStream noise(seed);
  SensitivityPlan plan;
  plan.knobs = {Knob{"knob", "/k", false, 0.5, "", 0.0, 1.0, ""}};
  plan.levels = {{0.0, 0.5, 1.0}};
  plan.declared_level = {1};
  std::vector<double> luck(n);
  for (double& u : luck) u = 2.0 * noise.normal();
  std::vector<PredictedTest> tests;
  for (std::size_t level : {0u, 2u}) {
    for (std::size_t s = 0; s < n; ++s) {
      plan.runs.push_back({0, level, 0, s + 1, {}});
      const double y = 10.0 * static_cast<double>(level) + shared * luck[s] + noise.normal();
      tests.push_back({0, true, observe_push(y, y + 1.0)});
    }
  }
  return {plan, tests};
}

}  // namespace

TEST_CASE("the shared seeds' cancelling is measured on the sensitivity runs, paired by seed", "[loop]") {
  auto [plan, tests] = paired_runs(2000, 1.0, 3);
  std::vector<SeedPairing> p = seed_pairings(plan, tests, lateral_observables());
  REQUIRE(p.size() == 2);  // one knob, one condition, two observables
  CHECK(p[0].pairs == 2000);
  // The estimates' sd at 2000 pairs is about 0.01 for the ratio and the correlation.
  CHECK(p[0].variance_ratio == Approx(0.2).margin(0.04));
  CHECK(p[0].correlation == Approx(0.8).margin(0.04));

  auto [independent_plan, independent_tests] = paired_runs(2000, 0.0, 4);
  p = seed_pairings(independent_plan, independent_tests, lateral_observables());
  CHECK(p[0].variance_ratio == Approx(1.0).margin(0.1));
  CHECK(p[0].correlation == Approx(0.0).margin(0.06));

  // A run that made no test drops its pair; fewer than three pairs give no figure.
  auto [few_plan, few_tests] = paired_runs(4, 1.0, 5);
  few_tests[1].made = false;
  few_tests[6].made = false;  // level 2, seed 3
  p = seed_pairings(few_plan, few_tests, lateral_observables());
  CHECK(p.empty());
  few_tests[6].made = true;
  p = seed_pairings(few_plan, few_tests, lateral_observables());
  REQUIRE(p.size() == 2);
  CHECK(p[0].pairs == 3);

  LoopInput input;
  input.observables = lateral_observables();
  input.conditions.resize(1);
  input.conditions[0].name = "bed";
  const nlohmann::json doc = seed_pairing_json(p, few_plan, input);
  CHECK(doc.at("pairings").at(0).at("condition") == "bed");
  CHECK(doc.at("mean_variance_ratio").contains("plateau_n"));
}

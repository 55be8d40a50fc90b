// The residual analysis of the loop against results it must agree with: Welch's test for one condition
// (by hand for the data below: t = 2.28 / sqrt(1.935/5 + 1.417/5) = 2.7846, df = 7.8134), the closed forms of
// a weighted mean and of a two-point slope, and the family-wise error under the null (at most alpha, by
// Holm's theorem) and the power at the detectable size it reports (by its definition), by simulation.
#include "loop/residuals.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "loop/observables.hpp"
#include "stats/hypothesis_tests.hpp"
#include "stats/random.hpp"

using namespace ballast;
using namespace ballast::loop;

namespace {

// A heap with the given angle (H fixed at 0.3 m, four equal L), so that tests can set angles directly.
Observations heap_with_angle(double angle_deg) {
  const double l = 0.3 / std::tan(angle_deg * M_PI / 180.0);
  return observe_heap(0.3, {l, l, l, l});
}

std::vector<Observations> heaps(const std::vector<double>& angles) {
  std::vector<Observations> h;
  for (double a : angles) h.push_back(heap_with_angle(a));
  return h;
}

const ResidualTest& find_test(const ResidualReport& r, const std::string& kind, Observable o,
                              const std::string& covariate = "") {
  for (const ResidualTest& t : r.tests) {
    if (t.kind == kind && t.observable == o && t.covariate == covariate) return t;
  }
  FAIL("no " << kind << " test");
  return r.tests.front();
}

}  // namespace

TEST_CASE("a heap's observables follow Eq. 2", "[loop]") {
  // The seed paper's Table 2, test 1 (cm): H 32.6, L 36.0 39.5 43.0 35.6: alpha = arctan(4 x 32.6 / 154.1).
  const Observations h = observe_heap(0.326, {0.360, 0.395, 0.430, 0.356});
  CHECK(h[kAngle] == Approx(std::atan(4 * 32.6 / 154.1) * 180.0 / M_PI));
  CHECK(h[kAngle] == Approx(40.23).margin(0.01));
  CHECK(h[kMeanRadius] == Approx(0.38525));
  CHECK(h[kHeight] == 0.326);
  CHECK_THROWS(observe_heap(0.3, {}));
  CHECK_THROWS(observe_heap(0.3, {0.2, -0.1}));
}

TEST_CASE("one condition's residual is Welch's test of the lab's and the model's heaps", "[loop]") {
  const std::vector<double> lab = {39.1, 41.2, 40.5, 38.7, 42.0}, model = {37.2, 38.9, 36.5, 39.4, 38.1};
  ConditionData c;
  c.name = "paper";
  c.measured = heaps(lab);
  c.predicted = heaps(model);
  const ResidualReport r = analyse_residuals({c});
  const Residual& angle = r.residuals.front();
  REQUIRE(angle.observable == kAngle);
  const stats::TTestResult welch = stats::welch_t_test(lab, model);
  CHECK(angle.residual == Approx(welch.difference).epsilon(1e-9));
  CHECK(angle.standard_error == Approx(welch.std_error).epsilon(1e-9));
  CHECK(angle.df == Approx(welch.df).epsilon(1e-9));
  CHECK(angle.p == Approx(welch.p).epsilon(1e-9));
  // By hand: means 40.3 and 38.02, variances 7.74/4 = 1.935 and 5.668/4 = 1.417; t = 2.28 / 0.81878,
  // df = 0.6704^2 / (0.387^2/4 + 0.2834^2/4) (Welch-Satterthwaite).
  CHECK(angle.residual == Approx(2.28).epsilon(1e-12));
  CHECK(angle.residual / angle.standard_error == Approx(2.7846).margin(1e-4));
  CHECK(angle.df == Approx(7.8134).margin(1e-4));
  // With one condition the bias test is that same test.
  const ResidualTest& bias = find_test(r, "bias", kAngle);
  CHECK(bias.p == Approx(welch.p).epsilon(1e-9));
  CHECK_FALSE(r.notes.empty());
}

TEST_CASE("the bias is the weighted mean residual and the trend the slope, with their standard errors",
          "[loop]") {
  // Two conditions with equal noise: the bias is the plain mean of the residuals, the trend the two-point
  // slope (r2 - r1) / (x2 - x1), with variances (se1^2 + se2^2) / 4 and (se1^2 + se2^2) / (x2 - x1)^2.
  ConditionData slow, fast;
  slow.name = "10 mm/s";
  fast.name = "100 mm/s";
  slow.measured = heaps({40.0, 41.0, 42.0});
  slow.predicted = heaps({38.0, 39.0, 40.0});
  fast.measured = heaps({30.0, 31.0, 32.0});
  fast.predicted = heaps({31.0, 32.0, 33.0});
  slow.covariates = {{"/cylinder/lift_speed", 0.01}};
  fast.covariates = {{"/cylinder/lift_speed", 0.1}};
  const ResidualReport r = analyse_residuals({slow, fast});
  const double se2 = 2.0 * 1.0 / 3.0;  // each residual: two samples of sd 1 and n 3
  const ResidualTest& bias = find_test(r, "bias", kAngle);
  CHECK(bias.estimate == Approx(0.5 * (2.0 + -1.0)).epsilon(1e-9));
  CHECK(bias.standard_error == Approx(std::sqrt(2.0 * se2 / 4.0)).epsilon(1e-9));
  CHECK(bias.df == Approx(8.0).epsilon(1e-9));  // four samples of n - 1 = 2, equal variances
  const ResidualTest& trend = find_test(r, "trend", kAngle, "/cylinder/lift_speed");
  CHECK(trend.estimate == Approx((-1.0 - 2.0) / 0.09).epsilon(1e-9));
  CHECK(trend.standard_error == Approx(std::sqrt(2.0 * se2) / 0.09).epsilon(1e-9));
  // Six tests per observable at most: bias, one trend, scatter; all three observables.
  CHECK(r.tests.size() == 9);
  for (const ResidualTest& t : r.tests) CHECK(t.p_holm >= t.p);
}

TEST_CASE("a single heap borrows the pooled scatter of the other conditions", "[loop]") {
  ConditionData a, b;
  a.name = "replicated";
  b.name = "single";
  a.measured = heaps({40.0, 42.0});
  b.measured = heaps({35.0});
  a.predicted = heaps({39.0, 41.0});
  b.predicted = heaps({36.0, 37.0});
  const ResidualReport r = analyse_residuals({a, b});
  const Residual& single = r.residuals[1];
  REQUIRE(single.condition == 1);
  CHECK(single.measured_noise.pooled);
  CHECK(single.measured_noise.df == 1.0);
  CHECK(single.measured_sd == Approx(std::sqrt(2.0)));
  ConditionData lonely = b;
  CHECK_THROWS_WITH(analyse_residuals({lonely}), Catch::Contains("laboratory's scatter is unknown"));
}

TEST_CASE("under the null the family's false alarms stay at alpha, and the detectable bias is detected",
          "[loop]") {
  // Three conditions at three lift speeds, five lab heaps and six model seeds each, noise sd 1.5 deg on the
  // angle (H and L move with it). 400 data sets without an effect, then 400 with a bias of the size the
  // report calls detectable.
  stats::RandomStream noise(20261218);
  auto data_set = [&](double bias) {
    std::vector<ConditionData> conditions;
    for (double speed : {0.01, 0.04, 0.1}) {
      ConditionData c;
      c.name = std::to_string(speed);
      c.covariates = {{"/cylinder/lift_speed", speed}};
      const double angle = 38.0 - 60.0 * speed;
      for (int k = 0; k < 5; ++k) c.measured.push_back(heap_with_angle(angle + bias + 1.5 * noise.normal()));
      for (int k = 0; k < 6; ++k) c.predicted.push_back(heap_with_angle(angle + 1.5 * noise.normal()));
      conditions.push_back(c);
    }
    return analyse_residuals(conditions);
  };
  int false_alarms = 0;
  double detectable = 0.0;
  for (int k = 0; k < 400; ++k) {
    const ResidualReport r = data_set(0.0);
    false_alarms += r.beyond_noise;
    detectable += find_test(r, "bias", kAngle).detectable / 400.0;
  }
  // Holm holds the family-wise error at 0.05 (conservatively: the tests are correlated); 400 draws give a
  // binomial sd of 1.1%, so 8% is beyond any chance.
  CHECK(false_alarms < 32);
  int detected = 0;
  for (int k = 0; k < 400; ++k)
    detected += find_test(data_set(detectable), "bias", kAngle).beyond_noise;
  // Power 0.8 at the first Holm step by construction; the bias test often comes later in the order, so a
  // little less, but not much.
  INFO("detectable bias " << detectable << " deg, detected in " << detected << " of 400");
  CHECK(detected > 0.7 * 400);
  CHECK(detectable > 1.0);
  CHECK(detectable < 4.0);
}

TEST_CASE("lateral pushes are residuals of their own observables: resistance at 2 mm and plateau",
          "[loop][lateral]") {
  // Three field rounds and four model seeds of one bed (kN written as N). The residual of each observable
  // is Welch's test of the rounds against the seeds, as for heaps, under the lateral set's names.
  const std::vector<double> field_2mm = {9200.0, 10100.0, 9700.0}, field_plateau = {11800.0, 12900.0, 12300.0};
  const std::vector<double> model_2mm = {7400.0, 7900.0, 7600.0, 7700.0},
                            model_plateau = {11900.0, 12500.0, 12100.0, 12600.0};
  ConditionData c;
  c.name = "bed after tamping";
  for (std::size_t k = 0; k < field_2mm.size(); ++k) {
    c.measured.push_back(observe_push(field_2mm[k], field_plateau[k]));
  }
  for (std::size_t k = 0; k < model_2mm.size(); ++k) {
    c.predicted.push_back(observe_push(model_2mm[k], model_plateau[k]));
  }
  const ResidualReport r = analyse_residuals({c}, 0.05, 0.8, lateral_observables());
  REQUIRE(r.residuals.size() == 2);
  CHECK(r.observables.names[r.residuals[0].observable] == "resistance_at_2mm_n");
  CHECK(r.observables.names[r.residuals[1].observable] == "plateau_n");
  const stats::TTestResult at_2mm = stats::welch_t_test(field_2mm, model_2mm);
  const stats::TTestResult plateau = stats::welch_t_test(field_plateau, model_plateau);
  CHECK(r.residuals[0].residual == Approx(at_2mm.difference).epsilon(1e-12));
  CHECK(r.residuals[0].p == Approx(at_2mm.p).epsilon(1e-9));
  CHECK(r.residuals[1].p == Approx(plateau.p).epsilon(1e-9));
  // The model is 2,050 N low at 2 mm and right at the plateau: the bias at 2 mm is beyond the noise of the
  // family of four tests (bias and scatter of two observables, Holm at 0.05), the plateau's is not.
  INFO("Welch p at 2 mm " << at_2mm.p << ", at the plateau " << plateau.p);
  CHECK(at_2mm.p < 0.05 / 4);
  CHECK(plateau.p > 0.5);
  CHECK(find_test(r, "bias", kResistanceAt2mm).beyond_noise);
  CHECK_FALSE(find_test(r, "bias", kPlateau).beyond_noise);

  // Heaps are not pushes: a set the observations do not match is refused by name.
  CHECK_THROWS_WITH(analyse_residuals({c}), Catch::Contains("another kind of test than repose"));
  CHECK_THROWS(observe_push(std::nan(""), 1.0));
}

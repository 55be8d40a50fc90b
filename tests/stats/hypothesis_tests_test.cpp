// Verification t tests on the seed paper's runs 37.9, 41.2, 39.3 deg (section 6.1) against the lab angle,
// and the equivalence test. Figures from shared/reference/seed-paper.json (notes) and closed forms.
#include "stats/hypothesis_tests.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "stats/errors.hpp"
#include "stats/lab_repose.hpp"

using namespace ballast::stats;

namespace {

const std::vector<double> kVerification{37.9, 41.2, 39.3};  // seed paper, section 6.1

/// The ten angles of Table 2, from its raw H and L (cm) with Eq. (2).
std::vector<double> table2_angles() {
  const double h[] = {32.6, 32.3, 32.0, 31.0, 29.5, 27.0, 28.7, 29.0, 30.0, 27.4};
  const double l[][4] = {{36.0, 39.5, 43.0, 35.6}, {36.0, 25.0, 31.0, 36.0}, {36.0, 45.0, 35.0, 31.5},
                         {35.0, 27.0, 36.0, 29.0}, {30.0, 42.0, 39.5, 37.0}, {40.0, 39.0, 40.0, 52.0},
                         {43.0, 39.0, 37.0, 36.0}, {35.0, 37.0, 43.0, 30.0}, {27.0, 31.0, 34.0, 33.0},
                         {31.0, 42.0, 41.0, 29.0}};
  std::vector<ReposeHeap> heaps;
  for (int t = 0; t < 10; ++t)
    heaps.push_back({h[t] / 100, {l[t][0] / 100, l[t][1] / 100, l[t][2] / 100, l[t][3] / 100}, {}});
  return summarise_repose_tests(heaps, 1e-4).alpha_deg;
}

/// Student t with 2 df: P(T > t) = (1 - t / sqrt(2 + t^2)) / 2.
double t2_upper(double t) { return 0.5 * (1.0 - t / std::sqrt(2.0 + t * t)); }

}  // namespace

TEST_CASE("one-sample t test of the verification runs against 39.78: t = -0.33, p = 0.77", "[stats][ttest]") {
  const TTestResult test = one_sample_t_test(kVerification, 39.78);
  // By hand: mean 118.4 / 3; deviations -1.5667, 1.7333, -0.1667; variance 5.48667 / 2.
  const double mean = 118.4 / 3.0;
  const double variance =
      (std::pow(37.9 - mean, 2) + std::pow(41.2 - mean, 2) + std::pow(39.3 - mean, 2)) / 2.0;
  CHECK(test.difference == Approx(mean - 39.78));
  CHECK(test.std_error == Approx(std::sqrt(variance / 3.0)));
  CHECK(test.df == 2.0);
  CHECK(test.t == Approx(-0.33).margin(0.005));  // seed-paper.json notes: t = -0.33, df 2, p = 0.77
  CHECK(test.p == Approx(0.77).margin(0.005));
  CHECK(test.p == Approx(2.0 * t2_upper(std::fabs(test.t))).epsilon(1e-12));
  // 95% interval: difference +- t_{0.975, 2} se with t_{0.975, 2} = 4.302653 (closed form sqrt(2 / (1 -
  // 0.95^2) - 2)).
  const double critical = std::sqrt(2.0 / (1.0 - 0.95 * 0.95) - 2.0);
  CHECK(test.ci_high - test.difference == Approx(critical * test.std_error).epsilon(1e-10));
  CHECK(test.ci_low < 0.0);
  CHECK(test.ci_high > 0.0);
}

TEST_CASE("Welch's test of the verification runs against the ten lab angles: t = -0.21, df 9.0, p = 0.84",
          "[stats][ttest]") {
  const TTestResult test = welch_t_test(kVerification, table2_angles());
  CHECK(test.t == Approx(-0.21).margin(0.005));  // seed-paper.json notes
  CHECK(test.df == Approx(9.0).margin(0.05));
  CHECK(test.p == Approx(0.84).margin(0.005));
  // Pooled two-sample test: p = 0.89 (seed-paper.json notes).
  CHECK(pooled_t_test(kVerification, table2_angles()).p == Approx(0.89).margin(0.005));
  // Paired with lab tests 1-3, which the paper does not give: p = 0.065 (seed-paper.json notes), not its
  // 0.65.
  const std::vector<double> lab = table2_angles();
  CHECK(paired_t_test(kVerification, {lab[0], lab[1], lab[2]}).p == Approx(0.065).margin(0.0005));
  CHECK_THROWS_AS(paired_t_test(kVerification, lab), InputError);
  CHECK_THROWS_AS(one_sample_t_test({1.0}, 0.0), InputError);
}

TEST_CASE("equivalence (TOST): the runs agree within the lab's sd of 4.00 deg, not within its se of 1.27",
          "[stats][ttest]") {
  const TTestResult test = one_sample_t_test(kVerification, 39.78);
  const EquivalenceResult wide = equivalence_test(test, 4.0);
  // With 2 df the one-sided p-values have the closed form above.
  CHECK(wide.p_lower == Approx(t2_upper((test.difference + 4.0) / test.std_error)).epsilon(1e-12));
  CHECK(wide.p_upper == Approx(t2_upper((4.0 - test.difference) / test.std_error)).epsilon(1e-12));
  CHECK(wide.p == std::max(wide.p_lower, wide.p_upper));
  CHECK(wide.equivalent);
  CHECK(wide.ci_low > -4.0);
  CHECK(wide.ci_high < 4.0);
  const EquivalenceResult narrow = equivalence_test(test, 1.27);
  CHECK_FALSE(narrow.equivalent);
  CHECK(narrow.p > 0.05);
  CHECK((narrow.ci_low < -1.27 || narrow.ci_high > 1.27));
  CHECK_THROWS_AS(equivalence_test(test, 0.0), InputError);
}

TEST_CASE("Holm's adjustment follows its definition", "[stats][hypothesis]") {
  // By Holm's definition (as R's p.adjust(p, "holm") computes it): sorted 0.005, 0.01, 0.03, 0.04 times
  // 4, 3, 2, 1 are 0.02, 0.03, 0.06, 0.04, made monotone: 0.02, 0.03, 0.06, 0.06.
  const std::vector<double> adjusted = holm_adjusted({0.01, 0.04, 0.03, 0.005});
  REQUIRE(adjusted.size() == 4);
  CHECK(adjusted[0] == Approx(0.03));
  CHECK(adjusted[1] == Approx(0.06));
  CHECK(adjusted[2] == Approx(0.06));
  CHECK(adjusted[3] == Approx(0.02));
  // Capped at 1, and monotone in the order of the raw p-values.
  const std::vector<double> capped = holm_adjusted({0.6, 0.5});
  CHECK(capped[0] == 1.0);
  CHECK(capped[1] == 1.0);
  CHECK(holm_adjusted({}).empty());
}

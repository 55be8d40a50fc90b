// The laboratory repose statistics (seed paper Eqs. 2-7) on its Table 2.
#include "stats/lab_repose.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "stats/errors.hpp"

using namespace ballast::stats;

namespace {

/// Table 2 of the seed paper, which prints mm but means cm (shared/reference/seed-paper.json
/// lab_repose_test), converted to metres, with its printed L-bar column.
std::vector<ReposeHeap> table2() {
  const double h[] = {32.6, 32.3, 32.0, 31.0, 29.5, 27.0, 28.7, 29.0, 30.0, 27.4};
  const double l[][4] = {{36.0, 39.5, 43.0, 35.6}, {36.0, 25.0, 31.0, 36.0}, {36.0, 45.0, 35.0, 31.5},
                         {35.0, 27.0, 36.0, 29.0}, {30.0, 42.0, 39.5, 37.0}, {40.0, 39.0, 40.0, 52.0},
                         {43.0, 39.0, 37.0, 36.0}, {35.0, 37.0, 43.0, 30.0}, {27.0, 31.0, 34.0, 33.0},
                         {31.0, 42.0, 41.0, 29.0}};
  const double l_bar[] = {37.34, 32.06, 35.90, 31.60, 35.60, 39.60, 36.74, 34.80, 31.00, 34.08};
  std::vector<ReposeHeap> heaps;
  for (int t = 0; t < 10; ++t) {
    heaps.push_back(
        {h[t] * 0.01, {l[t][0] * 0.01, l[t][1] * 0.01, l[t][2] * 0.01, l[t][3] * 0.01}, l_bar[t] * 0.01});
  }
  return heaps;
}

const LengthUnit kCm{"cm", 0.01};

}  // namespace

TEST_CASE("Table 2 from its raw H and L gives 39.80 +- 1.26 deg, sd 4.00, relative error 3.18%",
          "[stats][lab]") {
  const ReposeSummary summary = summarise_repose_tests(table2(), 0.005 * 0.01, kCm);
  REQUIRE(summary.n == 10);
  // Eq. (2) for test 1 by hand: arctan(4 x 32.6 / (36.0 + 39.5 + 43.0 + 35.6)) = arctan(130.4 / 154.1).
  CHECK(summary.alpha_deg[0] == Approx(std::atan(130.4 / 154.1) * 180 / std::numbers::pi));
  CHECK(summary.alpha_deg[0] == Approx(40.238).margin(0.0005));
  // From the raw values (seed-paper.json notes): 39.80, 4.00, 1.26, 3.18%. The paper
  // prints 39.78, 4.02, 1.27, 3.19% (Eqs. 3-7): close, not equal, and not reproducible from its own table.
  CHECK(summary.mean_deg == Approx(39.80).margin(0.005));
  CHECK(summary.sd_deg == Approx(4.00).margin(0.005));
  CHECK(summary.se_deg == Approx(1.26).margin(0.005));
  CHECK(summary.relative_error_pct == Approx(3.18).margin(0.005));
  CHECK(summary.se_deg == Approx(summary.sd_deg / std::sqrt(10.0)));
  CHECK(summary.relative_error_pct == Approx(100 * summary.se_deg / summary.mean_deg));
}

TEST_CASE("every printed L-bar of Table 2 disagrees with the mean of its L values, and each is named",
          "[stats][lab]") {
  const ReposeSummary summary = summarise_repose_tests(table2(), 0.005 * 0.01, kCm);
  // Means of L1..L4 by hand: test 1 (36.0 + 39.5 + 43.0 + 35.6) / 4 = 38.525 cm against the printed 37.34;
  // the smallest gap is test 2 (32.00 against 32.06), still beyond the 0.005 cm of rounding.
  REQUIRE(summary.warnings.size() == 10);
  CHECK_THAT(summary.warnings[0],
             Catch::Contains("test 1") && Catch::Contains("37.34 cm") && Catch::Contains("38.525 cm"));
  CHECK_THAT(summary.warnings[1], Catch::Contains("test 2") && Catch::Contains("32.06 cm"));
  // A printed mean that agrees is not reported.
  std::vector<ReposeHeap> agreeing = table2();
  for (ReposeHeap& heap : agreeing)
    heap.printed_mean_radius_m = (heap.radii_m[0] + heap.radii_m[1] + heap.radii_m[2] + heap.radii_m[3]) / 4;
  CHECK(summarise_repose_tests(agreeing, 0.005 * 0.01, kCm).warnings.empty());
}

TEST_CASE("bad laboratory data is refused naming the test and field", "[stats][lab]") {
  std::vector<ReposeHeap> heaps = table2();
  heaps[2].height_m = -0.3;
  CHECK_THROWS_WITH(summarise_repose_tests(heaps, 1e-4), Catch::Contains("tests/2 (test 3)/H"));
  heaps = table2();
  heaps[0].radii_m.clear();
  CHECK_THROWS_WITH(summarise_repose_tests(heaps, 1e-4), Catch::Contains("tests/0 (test 1)/L"));
  CHECK_THROWS_AS(summarise_repose_tests({table2()[0]}, 1e-4), InputError);
}

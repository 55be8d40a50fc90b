// Montgomery Example 11.2, full quadratic fitted in actual units (time in min, temperature in deg F), against
// R 4.2.2: every figure below is from shared/reference/rsm/montgomery_ccd.R.json, "quadratic_actual".
#include <catch2/catch.hpp>

#include "stats/term.hpp"
#include "stats_test_support.hpp"

using namespace ballast::stats;
using ballast::stats::test::relative;

namespace {

ResponseSurfaceFit actual_fit(SumOfSquares sums) {
  AnalysisOptions options;
  options.coding = Coding::Actual;
  options.sums = sums;
  return fit_response_surface(test::montgomery_data(), parse_terms("A,B,AB,A2,B2"), options);
}

}  // namespace

TEST_CASE("Montgomery 11.2 actual: coefficients and standard errors match R", "[stats][montgomery]") {
  const ResponseSurfaceFit fit = actual_fit(SumOfSquares::Partial);
  const double estimate[] = {-1430.68843822358,   7.80886517216387,    13.2717445364871,
                             0.00999999999999122, -0.0550579713037922, -0.0400534399353199};
  const double se[] = {152.851334289767,    1.15782321639663,    1.48460607855705,
                       0.00532580506925982, 0.00403936675182465, 0.00403936675182479};
  const double p[] = {3.302959899458e-05, 0.000266362516091582, 4.4566746123002e-05,
                      0.10251919076563,   2.69299707797517e-06, 2.26204409807608e-05};
  for (std::size_t j = 0; j < 6; ++j) {
    INFO("term " << term_name(fit.model.terms[j]));
    CHECK(fit.tests[j].estimate == relative(estimate[j]));
    CHECK(fit.tests[j].std_error == relative(se[j]));
    CHECK(fit.tests[j].p == relative(p[j]));
  }
}

TEST_CASE("Montgomery 11.2 actual: Type III differs from coded for the first-order terms, as in R",
          "[stats][montgomery]") {
  const ResponseSurfaceFit fit = actual_fit(SumOfSquares::Partial);
  // R drop1 on the actual-unit fit: A and B change with the origin, the highest-order terms do not.
  const double ss[] = {3.22553592608327, 5.66688109662319, 0.24999999999954, 13.1742038554062,
                       6.97210005248924};
  const double f[] = {45.4874238301115, 79.9159668793258, 3.52557101148634, 185.786364848468,
                      98.3225353371348};
  for (std::size_t j = 0; j < 5; ++j) {
    INFO("term " << term_name(fit.model.terms[j + 1]));
    CHECK(fit.anova.terms[j].ss == relative(ss[j]));
    CHECK(fit.anova.terms[j].f == relative(f[j]));
  }
  // Type I is the same as in coded units (each step adds a coding-closed set), as R shows.
  const ResponseSurfaceFit sequential = actual_fit(SumOfSquares::Sequential);
  const double ss1[] = {7.91980397039976, 2.12315072075892, 0.250000000000016, 10.9816486858038,
                        6.97210005248923};
  for (std::size_t j = 0; j < 5; ++j) CHECK(sequential.anova.terms[j].ss == relative(ss1[j]));
}

TEST_CASE("Montgomery 11.2: the coded fit carried to actual units equals R's actual fit, and back",
          "[stats][montgomery]") {
  AnalysisOptions options;
  const ResponseSurfaceFit coded =
      fit_response_surface(test::montgomery_data(), parse_terms("A,B,AB,A2,B2"), options);
  // quadratic_actual coef and se, in model order 1, A, B, AB, A2, B2 (the hierarchical set maps onto itself).
  const double estimate[] = {-1430.68843822358,   7.80886517216387,    13.2717445364871,
                             0.00999999999999122, -0.0550579713037922, -0.0400534399353199};
  const double se[] = {152.851334289767,    1.15782321639663,    1.48460607855705,
                       0.00532580506925982, 0.00403936675182465, 0.00403936675182479};
  REQUIRE(coded.actual.terms.size() == 6);
  for (std::size_t j = 0; j < 6; ++j) {
    INFO("term " << term_name(coded.actual.terms[j]));
    CHECK(term_name(coded.actual.terms[j]) == term_name(coded.model.terms[j]));
    CHECK(coded.actual.coefficients[static_cast<Eigen::Index>(j)] == relative(estimate[j]));
    CHECK(coded.actual.std_errors[static_cast<Eigen::Index>(j)] == relative(se[j]));
  }
  const ResponseSurfaceFit actual = actual_fit(SumOfSquares::Partial);
  // quadratic_coded coef, from the actual fit carried to coded units.
  const double coded_estimate[] = {79.9399546064001,  0.995050252588155, 0.515202795622151,
                                   0.249999999999976, -1.37644928259476, -1.00133599838293};
  for (std::size_t j = 0; j < 6; ++j) {
    CHECK(actual.coded.coefficients[static_cast<Eigen::Index>(j)] == relative(coded_estimate[j]));
  }
  CHECK(actual.statistics.r2 == relative(0.982730676505022));
  CHECK(actual.statistics.pred_r2 == relative(0.918120752924393));
  CHECK(actual.statistics.adequate_precision == relative(22.9898864781365));
}

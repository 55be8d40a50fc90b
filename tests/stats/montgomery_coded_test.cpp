// Montgomery Example 11.2, full quadratic in coded units, against R 4.2.2 (lm, anova, drop1):
// every figure below is from shared/reference/rsm/montgomery_ccd.R.json, "quadratic_coded".
#include <catch2/catch.hpp>

#include "stats/term.hpp"
#include "stats_test_support.hpp"

using namespace ballast::stats;
using ballast::stats::test::relative;

namespace {

ResponseSurfaceFit coded_fit(SumOfSquares sums) {
  AnalysisOptions options;
  options.coding = Coding::Coded;
  options.sums = sums;
  return fit_response_surface(test::montgomery_data(), parse_terms("A,B,AB,A2,B2"), options);
}

}  // namespace

TEST_CASE("Montgomery 11.2 coded: coefficients, standard errors, t and p match R", "[stats][montgomery]") {
  const ResponseSurfaceFit fit = coded_fit(SumOfSquares::Partial);
  REQUIRE(fit.model.terms.size() == 6);
  // R: coef(summary(lm)) for (Intercept), A, B, I(A * B), I(A^2), I(B^2).
  const double estimate[] = {79.9399546064001,  0.995050252588155, 0.515202795622151,
                             0.249999999999976, -1.37644928259476, -1.00133599838293};
  const double se[] = {0.119088619524876, 0.0941549309594634, 0.0941549309594634,
                       0.133145126731523, 0.10098416879564,   0.10098416879564};
  const double t[] = {671.264432532124, 10.5682224228549,  5.4718620721411,
                      1.87765039650367, -13.6303472020476, -9.91577204947157};
  const double p[] = {4.30030002861699e-18, 1.48448600789023e-05, 0.000934010534732967,
                      0.102519190765468,    2.69299707798012e-06, 2.26204409808011e-05};
  for (std::size_t j = 0; j < 6; ++j) {
    INFO("term " << term_name(fit.model.terms[j]));
    CHECK(fit.tests[j].estimate == relative(estimate[j]));
    CHECK(fit.tests[j].std_error == relative(se[j]));
    CHECK(fit.tests[j].t == relative(t[j]));
    CHECK(fit.tests[j].p == relative(p[j]));
    // The coded form is the fit itself.
    CHECK(fit.coded.coefficients[static_cast<Eigen::Index>(j)] == relative(estimate[j]));
    CHECK(fit.coded.std_errors[static_cast<Eigen::Index>(j)] == relative(se[j]));
  }
}

TEST_CASE("Montgomery 11.2 coded: model, residual, lack of fit and pure error match R",
          "[stats][montgomery]") {
  const ResponseSurfaceFit fit = coded_fit(SumOfSquares::Partial);
  const Anova& a = fit.anova;
  CHECK(a.model.ss == relative(28.2467034294511));
  CHECK(a.model.df == 5);
  CHECK(a.model.f == relative(79.6686070248464));
  CHECK(a.model.p == relative(5.14703043138876e-06));
  CHECK(a.residual.ss == relative(0.496373493625895));
  CHECK(a.residual.df == 7);
  CHECK(a.residual.ms == relative(0.0709104990894135));
  REQUIRE(a.pure_error);
  CHECK(a.pure_error->ss == relative(0.211999999999997));
  CHECK(a.pure_error->df == 4);
  REQUIRE(a.lack_of_fit);
  CHECK(a.lack_of_fit->ss == relative(0.284373493625897));
  CHECK(a.lack_of_fit->df == 3);
  CHECK(a.lack_of_fit->f == relative(1.78851253852768));
  CHECK(a.lack_of_fit->p == relative(0.28856398823365));
  CHECK(a.total.ss == relative(28.2467034294511 + 0.496373493625895));
  CHECK(a.total.df == 12);
}

TEST_CASE("Montgomery 11.2 coded: Type III (drop1) sums of squares, F and p match R", "[stats][montgomery]") {
  const ResponseSurfaceFit fit = coded_fit(SumOfSquares::Partial);
  // R drop1(..., test = "F") for A, B, I(A*B), I(A^2), I(B^2).
  const double ss[] = {7.91980397039975, 2.12315072075893, 0.249999999999951, 13.1742038554056,
                       6.97210005248895};
  const double f[] = {111.687325178933, 29.9412745365363, 3.52557101149038, 185.786364848367,
                      98.3225353370815};
  const double p[] = {1.48448600789022e-05, 0.000934010534732966, 0.102519190765468, 2.69299707798012e-06,
                      2.26204409808011e-05};
  REQUIRE(fit.anova.terms.size() == 5);
  for (std::size_t j = 0; j < 5; ++j) {
    INFO("term " << term_name(fit.model.terms[j + 1]));
    CHECK(fit.anova.terms[j].ss == relative(ss[j]));
    CHECK(fit.anova.terms[j].df == 1);
    CHECK(fit.anova.terms[j].f == relative(f[j]));
    CHECK(fit.anova.terms[j].p == relative(p[j]));
  }
}

TEST_CASE("Montgomery 11.2 coded: Type I (anova) sums of squares, F and p match R", "[stats][montgomery]") {
  const ResponseSurfaceFit fit = coded_fit(SumOfSquares::Sequential);
  // R anova(lm) for A, B, I(A*B), I(A^2), I(B^2), in formula order.
  const double ss[] = {7.91980397039975, 2.12315072075893, 0.24999999999995, 10.9816486858039,
                       6.97210005248895};
  const double f[] = {111.687325178933, 29.9412745365363, 3.52557101149037, 154.866329060196,
                      98.3225353370815};
  const double p[] = {1.48448600789022e-05, 0.000934010534732966, 0.102519190765469, 4.97928605943021e-06,
                      2.26204409808012e-05};
  for (std::size_t j = 0; j < 5; ++j) {
    INFO("term " << term_name(fit.model.terms[j + 1]));
    CHECK(fit.anova.terms[j].ss == relative(ss[j]));
    CHECK(fit.anova.terms[j].f == relative(f[j]));
    CHECK(fit.anova.terms[j].p == relative(p[j]));
  }
}

TEST_CASE("Montgomery 11.2 coded: R^2, adjusted and predicted R^2, PRESS, sd, CV, adequate precision match R",
          "[stats][montgomery]") {
  const FitStatistics s = coded_fit(SumOfSquares::Partial).statistics;
  CHECK(s.r2 == relative(0.982730676505014));
  CHECK(s.adj_r2 == relative(0.970395445437166));
  CHECK(s.press == relative(2.35346149709955));
  CHECK(s.pred_r2 == relative(0.918120752924332));
  CHECK(s.sd == relative(0.266290253463046));
  CHECK(s.mean == relative(78.4769230769231));
  CHECK(s.cv_pct == relative(0.339323004804901));
  CHECK(s.adequate_precision == relative(22.9898864781295));
}

TEST_CASE("Montgomery 11.2 coded: leverages and fitted values match R", "[stats][montgomery]") {
  const ResponseSurfaceFit fit = coded_fit(SumOfSquares::Partial);
  // R hatvalues(lm) and fitted(lm), runs 1-13 in file order.
  const double leverage[] = {0.62507551596156,  0.62507551596156,  0.62507551596156,  0.62507551596156,
                             0.199999992701477, 0.199999992701476, 0.199999992701476, 0.199999992701476,
                             0.199999992701476, 0.624924493161594, 0.624924493161594, 0.624924493161595,
                             0.624924493161594};
  const double fitted[] = {76.3019162772122, 76.8323218684565, 77.7920167823885, 79.3224223736327,
                           79.9399546064001, 79.9399546064001, 79.9399546064001, 79.9399546064001,
                           79.9399546064001, 78.594888473737,  75.7808863594177, 78.666384169587,
                           77.2093906635676};
  REQUIRE(fit.runs.size() == 13);
  for (std::size_t i = 0; i < 13; ++i) {
    INFO("run " << i + 1);
    CHECK(fit.runs[i].leverage == relative(leverage[i]));
    CHECK(fit.runs[i].fitted == relative(fitted[i]));
    // Internally studentised residual, from its definition with R's figures: e / sqrt(MS_E (1 - h)).
    const double residual = fit.runs[i].residual;
    CHECK(fit.runs[i].studentised_residual ==
          relative(residual / std::sqrt(0.0709104990894135 * (1.0 - leverage[i]))));
  }
  // The full quadratic is hierarchical: no coding warning.
  CHECK(fit.hierarchy_gaps.empty());
  CHECK_FALSE(fit.other_coding);
}

// The seed paper's regression (Eq. 20, actual units) on its Box-Behnken design (Table 3): the figures of
// Table 5, the recovery of Eq. 20's coefficients by a fit, and the coding warning for its non-hierarchical
// term set. Paper figures are from shared/reference/seed-paper.json.
#include <catch2/catch.hpp>
#include <cmath>

#include "stats/design.hpp"
#include "stats/random.hpp"
#include "stats/response_surface.hpp"
#include "stats/term.hpp"

using namespace ballast::stats;

namespace {

// Eq. (20): theta = 27.73 - 25.63 B + 216.87 C + 132.29 AB - 566.07 BC + 53.91 B^2 - 80.03 A^2 B
//                   - 196.04 A B^2 + 352.53 B^2 C + 121.58 A^2 B^2 (seed-paper.json eq20_actual_units).
const char* const kEq20Terms = "B,C,AB,BC,B2,A2B,AB2,B2C,A2B2";
const double kEq20[] = {27.73, -25.63, 216.87, 132.29, -566.07, 53.91, -80.03, -196.04, 352.53, 121.58};

double eq20(double a, double b, double c) {
  return 27.73 - 25.63 * b + 216.87 * c + 132.29 * a * b - 566.07 * b * c + 53.91 * b * b -
         80.03 * a * a * b - 196.04 * a * b * b + 352.53 * b * b * c + 121.58 * a * a * b * b;
}

ResponseData eq20_data(double noise_sd, std::uint64_t seed) {
  // Table 1 limits, Table 3 design (the Box-Behnken of design_test.cpp).
  const Design design = box_behnken(make_factors({0.5, 0.5, 0.0}, {1.0, 1.0, 0.3}), 3);
  ResponseData data;
  data.response_name = "angle_of_repose_deg";
  data.factors = design.factors;
  data.actual = design.actual();
  data.response.resize(data.actual.rows());
  RandomStream random(seed);
  for (Eigen::Index i = 0; i < data.actual.rows(); ++i) {
    data.response[i] =
        eq20(data.actual(i, 0), data.actual(i, 1), data.actual(i, 2)) + noise_sd * random.normal();
  }
  return data;
}

}  // namespace

TEST_CASE("Eq. 20 at the 15 runs of Table 3 has Table 5's mean, and adequate precision lands on Table 5's",
          "[stats][seed-paper]") {
  const ResponseData data = eq20_data(0.0, 1);
  const double mean = data.response.mean();
  CHECK(mean == Approx(35.18).margin(0.005));  // Table 5: Mean 35.18
  // Adequate precision as Design-Expert defines it: range of predictions at the runs over sqrt(p MS_E / n),
  // with p = 10 (Eq. 20 has 10 coefficients), MS_E = 0.35 (Table 4 residual mean square), n = 15.
  CHECK(adequate_precision(data.response, 10, 0.35) ==
        Approx(22.51).margin(0.15));  // Table 5: Precision 22.51
  // By hand: Eq. (20) ranges from 31.569375 (run A 0.75, B 1, C 0) to 42.42275 (A 0.75, B 0.5, C 0.3).
  CHECK(data.response.maxCoeff() - data.response.minCoeff() == Approx(42.42275 - 31.569375));
  // Table 5's CV 1.67% is sd / mean with sd = sqrt(1.73 / 5) (Table 4 residual SS over its 5 df) and this
  // mean.
  CHECK(100.0 * std::sqrt(1.73 / 5.0) / mean == Approx(1.67).margin(0.005));
}

TEST_CASE("fitting Eq. 20's terms in actual units to its values recovers its coefficients",
          "[stats][seed-paper]") {
  AnalysisOptions options;
  options.coding = Coding::Actual;
  const ResponseSurfaceFit fit = fit_response_surface(eq20_data(0.0, 1), parse_terms(kEq20Terms), options);
  REQUIRE(fit.actual.terms.size() == 10);
  for (std::size_t j = 0; j < 10; ++j) {
    INFO("term " << term_name(fit.actual.terms[j]));
    CHECK(term_name(fit.actual.terms[j]) == term_name(fit.model.terms[j]));
    CHECK(fit.actual.coefficients[static_cast<Eigen::Index>(j)] == Approx(kEq20[j]).epsilon(1e-9));
  }
  CHECK(fit.statistics.r2 == Approx(1.0).margin(1e-12));
  // Not hierarchical (A and A2 are missing): the fit says so, and that the coded fit of these terms differs.
  REQUIRE(fit.other_coding);
  CHECK(fit.other_coding->coding == Coding::Coded);
  CHECK(fit.other_coding->estimable);
  CHECK(fit.other_coding->r2 < 0.9999);
  CHECK(fit.other_coding->largest_fitted_difference > 0.01);
  REQUIRE_FALSE(fit.warnings.empty());
  CHECK_THAT(fit.warnings.front(),
             Catch::Contains("not hierarchical") &&
                 Catch::Contains("A (contained in AB, A2B, AB2, A2B2); A2 (contained in A2B, A2B2)") &&
                 Catch::Contains("in actual units"));
  // Written in coded units, the same surface needs the missing terms.
  bool has_a = false;
  for (const Term& term : fit.coded.terms) has_a = has_a || term_name(term) == "A";
  CHECK(has_a);
}

TEST_CASE("with noise of sd 0.6 deg, Eq. 20's coefficients fall within 3 standard errors of the fit",
          "[stats][seed-paper]") {
  AnalysisOptions options;
  options.coding = Coding::Actual;
  const ResponseSurfaceFit fit =
      fit_response_surface(eq20_data(0.6, 20240607), parse_terms(kEq20Terms), options);
  for (std::size_t j = 0; j < 10; ++j) {
    INFO("term " << term_name(fit.model.terms[j]) << " estimate " << fit.tests[j].estimate << " se "
                 << fit.tests[j].std_error);
    CHECK(std::fabs(fit.tests[j].estimate - kEq20[j]) < 3.0 * fit.tests[j].std_error);
  }
  // The residual sd estimates the noise: with 5 degrees of freedom, within a factor of 2.
  CHECK(fit.statistics.sd > 0.3);
  CHECK(fit.statistics.sd < 1.2);
}

TEST_CASE("the terms' derivatives give Eq. (20)'s gradient, as its central differences do", "[stats][term]") {
  // The analytic derivative of each term, summed with Eq. (20)'s coefficients, against a central difference
  // of eq20 itself (step 1e-6: its error is of order 1e-9 for this quartic).
  std::vector<Term> terms;
  for (const char* name : {"1", "B", "C", "AB", "BC", "B2", "A2B", "AB2", "B2C", "A2B2"}) terms.push_back(parse_term(name));
  REQUIRE(terms.size() == std::size(kEq20));
  const Eigen::Vector3d at(0.72, 0.56, 0.27);  // the paper's optimum
  for (std::size_t factor = 0; factor < 3; ++factor) {
    double analytic = 0.0;
    for (std::size_t t = 0; t < terms.size(); ++t) analytic += kEq20[t] * terms[t].derivative(at, factor);
    Eigen::Vector3d up = at, down = at;
    up[static_cast<Eigen::Index>(factor)] += 1e-6;
    down[static_cast<Eigen::Index>(factor)] -= 1e-6;
    const double numeric = (eq20(up[0], up[1], up[2]) - eq20(down[0], down[1], down[2])) / 2e-6;
    INFO("factor " << factor);
    CHECK(analytic == Approx(numeric).margin(1e-6));
  }
  CHECK(parse_term("A2B").derivative(Eigen::Vector2d(2.0, 3.0), 0) == 12.0);  // 2 a b
  CHECK(parse_term("A2B").derivative(Eigen::Vector2d(2.0, 3.0), 1) == 4.0);   // a^2
  CHECK(parse_term("1").derivative(Eigen::Vector2d(2.0, 3.0), 0) == 0.0);
}

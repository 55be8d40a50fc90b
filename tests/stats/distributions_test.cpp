// The regularised incomplete beta function and the t and F distributions, against closed forms and printed
// tables.
#include "stats/distributions.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace ballast::stats;

namespace {

double binomial(int n, int k) {
  double value = 1.0;
  for (int i = 1; i <= k; ++i) value = value * (n - k + i) / i;
  return value;
}

Approx relative(double expected, double tolerance) { return Approx(expected).epsilon(tolerance).margin(0.0); }

}  // namespace

TEST_CASE("incomplete beta with whole a and b equals the binomial tail sum", "[stats][distributions]") {
  // Abramowitz & Stegun 26.5.24 (with 6.6.4): I_x(a, b) = sum_{j=a}^{a+b-1} C(a+b-1, j) x^j (1-x)^(a+b-1-j).
  for (int a : {1, 2, 5, 13}) {
    for (int b : {1, 3, 7, 20}) {
      for (double x : {0.01, 0.2, 0.5, 0.77, 0.99}) {
        double sum = 0.0;
        for (int j = a; j <= a + b - 1; ++j)
          sum += binomial(a + b - 1, j) * std::pow(x, j) * std::pow(1 - x, a + b - 1 - j);
        INFO("a " << a << " b " << b << " x " << x);
        CHECK(regularized_incomplete_beta(a, b, x) == relative(sum, 1e-12));
      }
    }
  }
}

TEST_CASE("incomplete beta with a = b = 1/2 is the arcsine law", "[stats][distributions]") {
  // I_x(1/2, 1/2) = (2 / pi) asin(sqrt(x)).
  for (double x : {1e-8, 0.03, 0.5, 0.9, 0.999999}) {
    CHECK(regularized_incomplete_beta(0.5, 0.5, x) ==
          relative(2.0 / std::numbers::pi * std::asin(std::sqrt(x)), 1e-12));
  }
  CHECK(regularized_incomplete_beta(2.0, 3.0, 0.0) == 0.0);
  CHECK(regularized_incomplete_beta(2.0, 3.0, 1.0) == 1.0);
  CHECK(std::isnan(regularized_incomplete_beta(-1.0, 3.0, 0.5)));
  CHECK(std::isnan(regularized_incomplete_beta(1.0, 3.0, 1.5)));
}

TEST_CASE("t distribution: closed forms for 1 and 2 degrees of freedom", "[stats][distributions]") {
  for (double t : {-30.0, -2.0, -0.3, 0.0, 0.1, 1.0, 4.0, 1e3}) {
    INFO("t " << t);
    // df = 1 is the Cauchy distribution: P(T <= t) = 1/2 + atan(t) / pi.
    CHECK(t_cdf(t, 1.0) == relative(0.5 + std::atan(t) / std::numbers::pi, 1e-12));
    // df = 2: P(T <= t) = 1/2 + t / (2 sqrt(2 + t^2)).
    CHECK(t_cdf(t, 2.0) == relative(0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), 1e-12));
  }
  // Far tails keep their relative precision: df = 2, P(T > t) = (1 - t / sqrt(2 + t^2)) / 2 ~ 1 / (2 t^2).
  const double t = 1e6;
  CHECK(t_upper_tail(t, 2.0) ==
        relative(0.5 * (2.0 / (t * t + 2.0)) / (1.0 + t / std::sqrt(2.0 + t * t)), 1e-9));
  CHECK(t_two_sided_p(0.0, 5.0) == 1.0);
}

TEST_CASE("t quantiles match the printed table", "[stats][distributions]") {
  // Montgomery, Design and Analysis of Experiments, 8th ed., Appendix Table II (percentage points of t),
  // printed to 3 decimals: t_{alpha, df}.
  CHECK(t_quantile(1 - 0.025, 2) == Approx(4.303).margin(5e-4));
  CHECK(t_quantile(1 - 0.05, 2) == Approx(2.920).margin(5e-4));
  CHECK(t_quantile(1 - 0.005, 4) == Approx(4.604).margin(5e-4));
  CHECK(t_quantile(1 - 0.025, 7) == Approx(2.365).margin(5e-4));
  CHECK(t_quantile(1 - 0.025, 10) == Approx(2.228).margin(5e-4));
  CHECK(t_quantile(1 - 0.05, 30) == Approx(1.697).margin(5e-4));
  CHECK(t_quantile(1 - 0.0005, 5) == Approx(6.869).margin(5e-4));
  CHECK(t_quantile(0.025, 7) == Approx(-2.365).margin(5e-4));
  CHECK(t_quantile(0.5, 3) == 0.0);
  // The quantile inverts the distribution function to round-off.
  for (double p : {1e-10, 0.01, 0.3, 0.9, 0.999}) CHECK(t_cdf(t_quantile(p, 4.5), 4.5) == relative(p, 1e-10));
}

TEST_CASE("F distribution: closed form for 2 numerator degrees of freedom and the t relation",
          "[stats][distributions]") {
  for (double f : {0.01, 0.5, 1.0, 3.0, 50.0}) {
    for (double d2 : {1.0, 4.0, 7.5, 30.0}) {
      INFO("f " << f << " d2 " << d2);
      // P(F(2, d2) > f) = (1 + 2 f / d2)^(-d2 / 2).
      CHECK(f_upper_tail(f, 2.0, d2) == relative(std::pow(1.0 + 2.0 * f / d2, -d2 / 2.0), 1e-12));
      // F(1, d2) is the square of t(d2).
      CHECK(f_upper_tail(f, 1.0, d2) == relative(t_two_sided_p(std::sqrt(f), d2), 1e-12));
    }
  }
  CHECK(f_upper_tail(0.0, 3.0, 4.0) == 1.0);
}

TEST_CASE("F quantiles match the printed table", "[stats][distributions]") {
  // Montgomery, 8th ed., Appendix Table IV (percentage points of F), printed to 2 decimals: F_{alpha, v1,
  // v2}.
  CHECK(f_quantile(0.95, 3, 4) == Approx(6.59).margin(5e-3));
  CHECK(f_quantile(0.95, 9, 5) == Approx(4.77).margin(5e-3));
  CHECK(f_quantile(0.95, 1, 10) == Approx(4.96).margin(5e-3));
  CHECK(f_quantile(0.99, 5, 7) == Approx(7.46).margin(5e-3));
  CHECK(f_quantile(0.90, 3, 2) == Approx(9.16).margin(5e-3));
  for (double p : {0.05, 0.5, 0.99})
    CHECK(1.0 - f_upper_tail(f_quantile(p, 3.0, 4.0), 3.0, 4.0) == relative(p, 1e-10));
}

TEST_CASE("chi-square tails match closed forms and the printed table", "[stats][distributions]") {
  // Closed forms: P(chi2_2 > x) = exp(-x/2); P(chi2_1 > x) = P(|Z| > sqrt x) = P(|t_inf| > sqrt x).
  for (double x : {0.01, 0.5, 2.0, 7.0, 30.0}) {
    CHECK(chi_square_upper_tail(x, 2.0) == relative(std::exp(-0.5 * x), 1e-12));
    CHECK(chi_square_upper_tail(x, 1.0) == relative(std::erfc(std::sqrt(0.5 * x)), 1e-10));
  }
  // Montgomery, 8th ed., Appendix Table III (percentage points of chi-square), printed to 2 decimals.
  CHECK(chi_square_upper_tail(3.84, 1.0) == Approx(0.05).margin(2e-4));
  CHECK(chi_square_upper_tail(9.49, 4.0) == Approx(0.05).margin(2e-4));
  CHECK(chi_square_upper_tail(23.21, 10.0) == Approx(0.01).margin(1e-4));
  CHECK(chi_square_upper_tail(0.0, 3.0) == 1.0);
}

#include "stats/distributions.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ballast::stats {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The continued fraction of I_x(a, b) (Abramowitz & Stegun 26.5.8), by the modified Lentz method (Press et
/// al., Numerical Recipes, 3rd ed., section 6.4, betacf). Converges fast for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEpsilon = 1e-16;
  constexpr int kMaxIterations = 100000;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));  // even step d_{2m}
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));  // odd step d_{2m+1}
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) return h;
  }
  throw std::runtime_error("incomplete beta: continued fraction did not converge");
}

/// I_x(a, b) given both x and 1 - x, so that callers who know 1 - x more accurately than by subtraction
/// (a t statistic near zero, an F near zero) keep their precision.
double incomplete_beta(double a, double b, double x, double one_minus_x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(one_minus_x >= 0.0)) return kNaN;
  if (x == 0.0) return 0.0;
  if (one_minus_x == 0.0) return 1.0;
  // x^a (1-x)^b / B(a, b), in logarithms (A&S 26.5.8's prefactor).
  const double log_front =
      a * std::log(x) + b * std::log(one_minus_x) - (std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b));
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, one_minus_x) / b;
}

/// The smallest argument in [0, inf) where a decreasing function falls to `target`, by bracketing and
/// bisection.
template <typename Decreasing>
double solve_decreasing(Decreasing function, double target) {
  double low = 0.0, high = 1.0;
  while (function(high) > target) {
    low = high;
    high *= 2.0;
    if (!std::isfinite(high)) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 2000 && high - low > 4.0 * std::numeric_limits<double>::epsilon() * high; ++i) {
    const double middle = 0.5 * (low + high);
    (function(middle) > target ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(x >= 0.0 && x <= 1.0)) return kNaN;
  return incomplete_beta(a, b, x, 1.0 - x);
}

// A&S 26.7.1: P(|T| > t) = I_{df/(df+t^2)}(df/2, 1/2).
double t_two_sided_p(double t, double df) {
  if (std::isnan(t) || !(df > 0.0)) return kNaN;
  if (std::isinf(t)) return 0.0;
  const double t2 = t * t;
  return incomplete_beta(0.5 * df, 0.5, df / (df + t2), t2 / (df + t2));
}

double t_upper_tail(double t, double df) {
  const double half = 0.5 * t_two_sided_p(t, df);
  return t >= 0.0 ? half : 1.0 - half;
}

double t_cdf(double t, double df) {
  const double half = 0.5 * t_two_sided_p(t, df);
  return t >= 0.0 ? 1.0 - half : half;
}

double t_quantile(double probability, double df) {
  if (!(probability > 0.0 && probability < 1.0) || !(df > 0.0)) return kNaN;
  if (probability == 0.5) return 0.0;
  const double tail = probability > 0.5 ? 1.0 - probability : probability;
  const double t = solve_decreasing([df](double value) { return t_upper_tail(value, df); }, tail);
  return probability > 0.5 ? t : -t;
}

// A&S 26.6.2: P(F > f) = I_{df2/(df2 + df1 f)}(df2/2, df1/2).
double f_upper_tail(double f, double df1, double df2) {
  if (std::isnan(f) || !(df1 > 0.0) || !(df2 > 0.0)) return kNaN;
  if (f <= 0.0) return 1.0;
  if (std::isinf(f)) return 0.0;
  const double denominator = df2 + df1 * f;
  return incomplete_beta(0.5 * df2, 0.5 * df1, df2 / denominator, df1 * f / denominator);
}

double f_quantile(double probability, double df1, double df2) {
  if (!(probability > 0.0 && probability < 1.0) || !(df1 > 0.0) || !(df2 > 0.0)) return kNaN;
  return solve_decreasing([df1, df2](double value) { return f_upper_tail(value, df1, df2); },
                          1.0 - probability);
}

double regularized_upper_gamma(double a, double x) {
  if (!(a > 0.0) || std::isnan(x)) return kNaN;
  if (x <= 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // The series for P(a, x) (A&S 6.5.29), then Q = 1 - P.
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > 1e-17 * std::abs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return 1.0 - sum * std::exp(log_prefactor);
  }
  // The continued fraction for Q(a, x) (A&S 6.5.31), by the modified Lentz method.
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int n = 1; n < 1000; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(log_prefactor) * h;
}

double chi_square_upper_tail(double x, double df) {
  if (!(df > 0.0)) return kNaN;
  return regularized_upper_gamma(0.5 * df, 0.5 * x);
}

}  // namespace ballast::stats

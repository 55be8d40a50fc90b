#pragma once
/// The distributions behind every p-value and interval: the regularised incomplete beta function and, from
/// it, Student's t and Fisher's F (Abramowitz & Stegun 26.5.27, 26.6.2, 26.7.1); the incomplete gamma
/// function and, from it, the chi-square distribution.

namespace ballast::stats {

/// The regularised incomplete beta function I_x(a, b) for a, b > 0 and 0 <= x <= 1, evaluated with the
/// continued fraction of Abramowitz & Stegun 26.5.8 (modified Lentz), using the symmetry
/// I_x(a, b) = 1 - I_{1-x}(b, a) where that converges faster. Relative accuracy about 1e-14.
double regularized_incomplete_beta(double a, double b, double x);

/// P(T > t) for Student's t with `df` > 0 degrees of freedom (df need not be whole: Welch's test).
double t_upper_tail(double t, double df);

/// P(|T| > |t|) for Student's t with `df` degrees of freedom: the two-sided p-value of a t statistic.
double t_two_sided_p(double t, double df);

/// P(T <= t) for Student's t with `df` degrees of freedom.
double t_cdf(double t, double df);

/// The t with P(T <= t) = probability, for 0 < probability < 1 (so t_quantile(0.975, df) is the 95% two-sided
/// critical value).
double t_quantile(double probability, double df);

/// P(F > f) for Fisher's F with (df1, df2) degrees of freedom: the p-value of an F statistic.
double f_upper_tail(double f, double df1, double df2);

/// The f with P(F <= f) = probability, for 0 < probability < 1.
double f_quantile(double probability, double df1, double df2);

/// The regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a) for a > 0, x >= 0: the
/// series of Abramowitz & Stegun 6.5.29 below x = a + 1, the continued fraction 6.5.31 above.
double regularized_upper_gamma(double a, double x);

/// P(X > x) for a chi-square variable with `df` > 0 degrees of freedom.
double chi_square_upper_tail(double x, double df);

}  // namespace ballast::stats

#pragma once
/// t tests for verification runs: one-sample, paired, two-sample (Welch and pooled), with two-sided p-values
/// and the confidence interval of the difference, and the two one-sided tests (TOST) of equivalence within a
/// stated margin (Schuirmann 1987). With three runs a t test that fails to reject says little; TOST says
/// whether the runs are shown to agree.
#include <vector>

namespace ballast::stats {

/// A t test of a difference.
struct TTestResult {
  double difference =
      0.0;                 ///< mean - mu0 (one sample), mean of x - y (paired), mean x - mean y (two samples)
  double std_error = 0.0;  ///< of the difference
  double t = 0.0;          ///< difference / std_error
  double df = 0.0;         ///< degrees of freedom (Welch-Satterthwaite for Welch's test, not whole)
  double p = 0.0;          ///< two-sided
  double ci_low = 0.0;     ///< confidence interval of the difference
  double ci_high = 0.0;
  double confidence = 0.95;  ///< of the interval
};

/// One-sample t test of mean(x) = mu0 (x: at least 2 values). Throws InputError otherwise.
TTestResult one_sample_t_test(const std::vector<double>& x, double mu0, double confidence = 0.95);

/// Paired t test of mean(x - y) = 0 (equal lengths, at least 2 pairs).
TTestResult paired_t_test(const std::vector<double>& x, const std::vector<double>& y,
                          double confidence = 0.95);

/// Welch's two-sample t test of mean(x) = mean(y) without assuming equal variances (Welch 1947).
TTestResult welch_t_test(const std::vector<double>& x, const std::vector<double>& y,
                         double confidence = 0.95);

/// Student's two-sample t test with the pooled variance.
TTestResult pooled_t_test(const std::vector<double>& x, const std::vector<double>& y,
                          double confidence = 0.95);

/// Two one-sided tests of |true difference| < margin, from a t test's difference, standard error and df.
struct EquivalenceResult {
  double margin = 0.0;      ///< the equivalence margin, > 0
  double alpha = 0.05;      ///< level of each one-sided test
  double t_lower = 0.0;     ///< (difference + margin) / se, tests difference > -margin
  double t_upper = 0.0;     ///< (difference - margin) / se, tests difference < +margin
  double p_lower = 0.0;     ///< P(T > t_lower)
  double p_upper = 0.0;     ///< P(T < t_upper)
  double p = 0.0;           ///< max of the two: equivalence is shown when p < alpha
  bool equivalent = false;  ///< p < alpha
  double ci_low =
      0.0;  ///< the 1 - 2 alpha interval of the difference; inside (-margin, margin) iff equivalent
  double ci_high = 0.0;
};

/// TOST on a t test's result. Throws InputError for a margin <= 0 or alpha outside (0, 0.5).
EquivalenceResult equivalence_test(const TTestResult& test, double margin, double alpha = 0.05);

/// Holm's step-down adjustment of a family of p-values (Holm 1979): the k-th smallest becomes
/// max over j <= k of min(1, (m - j + 1) p_(j)); rejecting where the adjusted p < alpha holds the
/// family-wise error at alpha. In the input order; R's p.adjust(p, "holm").
std::vector<double> holm_adjusted(const std::vector<double>& p);

/// Sample mean.
double mean_of(const std::vector<double>& x);

/// Sample variance (n - 1 in the denominator).
double sample_variance(const std::vector<double>& x);

/// Sample standard deviation (n - 1 in the denominator).
double sample_sd(const std::vector<double>& x);

}  // namespace ballast::stats

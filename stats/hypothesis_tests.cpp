#include "stats/hypothesis_tests.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "stats/distributions.hpp"
#include "stats/errors.hpp"

namespace ballast::stats {

namespace {

void check_sample(const std::vector<double>& x, const std::string& name) {
  if (x.size() < 2) throw InputError(name + ": at least 2 values are needed");
  for (double value : x) {
    if (!std::isfinite(value)) throw InputError(name + ": values must be finite numbers");
  }
}

void check_confidence(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw InputError("confidence: must be between 0 and 1");
}

TTestResult finish(double difference, double std_error, double df, double confidence) {
  TTestResult result;
  result.difference = difference;
  result.std_error = std_error;
  result.t = difference / std_error;
  result.df = df;
  result.p = t_two_sided_p(result.t, df);
  result.confidence = confidence;
  const double half = t_quantile(1.0 - 0.5 * (1.0 - confidence), df) * std_error;
  result.ci_low = difference - half;
  result.ci_high = difference + half;
  return result;
}

}  // namespace

double sample_variance(const std::vector<double>& x) {
  const double m = mean_of(x);
  double sum = 0.0;
  for (double value : x) sum += (value - m) * (value - m);
  return sum / static_cast<double>(x.size() - 1);
}

double mean_of(const std::vector<double>& x) {
  double sum = 0.0;
  for (double value : x) sum += value;
  return sum / static_cast<double>(x.size());
}

double sample_sd(const std::vector<double>& x) { return std::sqrt(sample_variance(x)); }

TTestResult one_sample_t_test(const std::vector<double>& x, double mu0, double confidence) {
  check_sample(x, "sample");
  check_confidence(confidence);
  const double n = static_cast<double>(x.size());
  return finish(mean_of(x) - mu0, std::sqrt(sample_variance(x) / n), n - 1.0, confidence);
}

TTestResult paired_t_test(const std::vector<double>& x, const std::vector<double>& y, double confidence) {
  if (x.size() != y.size()) throw InputError("paired: both samples need the same number of values");
  std::vector<double> differences;
  for (std::size_t i = 0; i < x.size(); ++i) differences.push_back(x[i] - y[i]);
  return one_sample_t_test(differences, 0.0, confidence);
}

TTestResult welch_t_test(const std::vector<double>& x, const std::vector<double>& y, double confidence) {
  check_sample(x, "first sample");
  check_sample(y, "second sample");
  check_confidence(confidence);
  const double nx = static_cast<double>(x.size()), ny = static_cast<double>(y.size());
  const double vx = sample_variance(x) / nx, vy = sample_variance(y) / ny;
  // Welch-Satterthwaite degrees of freedom.
  const double df = (vx + vy) * (vx + vy) / (vx * vx / (nx - 1.0) + vy * vy / (ny - 1.0));
  return finish(mean_of(x) - mean_of(y), std::sqrt(vx + vy), df, confidence);
}

TTestResult pooled_t_test(const std::vector<double>& x, const std::vector<double>& y, double confidence) {
  check_sample(x, "first sample");
  check_sample(y, "second sample");
  check_confidence(confidence);
  const double nx = static_cast<double>(x.size()), ny = static_cast<double>(y.size());
  const double pooled = ((nx - 1.0) * sample_variance(x) + (ny - 1.0) * sample_variance(y)) / (nx + ny - 2.0);
  return finish(mean_of(x) - mean_of(y), std::sqrt(pooled * (1.0 / nx + 1.0 / ny)), nx + ny - 2.0,
                confidence);
}

EquivalenceResult equivalence_test(const TTestResult& test, double margin, double alpha) {
  if (!(margin > 0.0) || !std::isfinite(margin)) throw InputError("margin: must be a number > 0");
  if (!(alpha > 0.0 && alpha < 0.5)) throw InputError("alpha: must be between 0 and 0.5");
  EquivalenceResult result;
  result.margin = margin;
  result.alpha = alpha;
  result.t_lower = (test.difference + margin) / test.std_error;
  result.t_upper = (test.difference - margin) / test.std_error;
  result.p_lower = t_upper_tail(result.t_lower, test.df);
  result.p_upper = t_cdf(result.t_upper, test.df);
  result.p = std::max(result.p_lower, result.p_upper);
  result.equivalent = result.p < alpha;
  const double half = t_quantile(1.0 - alpha, test.df) * test.std_error;
  result.ci_low = test.difference - half;
  result.ci_high = test.difference + half;
  return result;
}

std::vector<double> holm_adjusted(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(m);
  double running = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    adjusted[order[k]] = running;
  }
  return adjusted;
}

}  // namespace ballast::stats

#pragma once
/// Residuals between measured and predicted observables, with the noise of both (the laboratory's
/// replicate scatter and the model's seed scatter), and the tests that say whether the model misses
/// something: an overall bias, a trend against each covariate that varies across the conditions, and a
/// scatter of the residuals beyond their noise. Holm's method holds the family-wise error of a data set.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "loop/observables.hpp"

namespace ballast::loop {

/// One condition: the laboratory's heaps, the model's heaps (one per seed) and the condition's covariates.
struct ConditionData {
  std::string name;
  std::vector<Observations> measured, predicted;
  /// The values of the fields that vary across the conditions (JSON pointers into the config: the lift speed
  /// "/cylinder/lift_speed" in m/s, ...); the same names in every condition.
  std::vector<std::pair<std::string, double>> covariates;
};

/// A sample's variance of its mean and the degrees of freedom of that estimate.
struct MeanVariance {
  double variance = 0.0;  ///< s^2 / n
  double df = 0.0;        ///< n - 1, or the pooled degrees of freedom
  bool pooled = false;    ///< a single heap: s from the pooled scatter of the other conditions
};

/// One condition's residual for one observable.
struct Residual {
  std::size_t condition = 0;
  Observable observable = kAngle;
  double measured_mean = 0.0, measured_sd = 0.0, predicted_mean = 0.0, predicted_sd = 0.0;
  std::size_t measured_n = 0, predicted_n = 0;
  MeanVariance measured_noise, predicted_noise;
  double residual = 0.0;        ///< measured minus predicted
  double standard_error = 0.0;  ///< sqrt of the two variances of the means
  double df = 0.0;              ///< Welch-Satterthwaite
  double p = 1.0;               ///< two-sided, of this residual alone (not adjusted)
};

/// One test of the family.
struct ResidualTest {
  std::string kind;       ///< "bias", "trend" or "scatter"
  std::string covariate;  ///< the trend's covariate; empty otherwise
  Observable observable = kAngle;
  /// bias: the inverse-variance weighted mean residual; trend: the weighted least-squares slope of the
  /// residuals (observable units per covariate unit); scatter: the sum of the squared normal scores.
  double estimate = 0.0;
  double standard_error = 0.0;  ///< of the estimate (0 for scatter)
  double df = 0.0;              ///< Satterthwaite's for a bias or trend; the number of conditions for scatter
  double p = 1.0;               ///< unadjusted
  double p_holm = 1.0;          ///< Holm-adjusted over the family
  bool beyond_noise = false;    ///< p_holm < alpha
  /// The smallest |estimate| the test detects with probability `power` at the level of Holm's first step
  /// (alpha over the family's size): (t_{1 - alpha/2m} + t_{power}) se. NaN for scatter.
  double detectable = 0.0;
};

/// Everything the residual analysis found.
struct ResidualReport {
  ObservableSet observables;  ///< what the conditions' observations are
  double alpha = 0.05, power = 0.8;
  std::vector<Residual> residuals;  ///< condition by condition, each observable in turn
  std::vector<ResidualTest> tests;  ///< the family: bias and scatter per observable, trends per covariate
  bool beyond_noise = false;        ///< any test of the family
  std::vector<std::string> notes;
};

/// Residuals and their tests, for every observable of `observables` (the conditions' observations hold one
/// value each, in its order). Throws stats::InputError, naming the condition, for a condition without a
/// measured or a predicted test or with observations of another set, or when no condition has two tests of
/// a kind to estimate its scatter.
ResidualReport analyse_residuals(const std::vector<ConditionData>& conditions, double alpha = 0.05,
                                 double power = 0.8, const ObservableSet& observables = repose_observables());

}  // namespace ballast::loop

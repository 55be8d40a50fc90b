#pragma once
/// Per-coefficient t tests with confidence intervals and per-run residual diagnostics of a least-squares fit
/// (Montgomery, Design and Analysis of Experiments, 8th ed., sections 10.4 and 10.7; R's summary.lm,
/// rstandard, rstudent and cooks.distance).
#include <vector>

#include "stats/regression.hpp"

namespace ballast::stats {

/// The test of one coefficient against zero.
struct CoefficientTest {
  double estimate = 0.0;   ///< the coefficient b_j
  double std_error = 0.0;  ///< sqrt(MS_residual [(X'X)^-1]_jj)
  double t = 0.0;          ///< estimate / std_error
  double p = 0.0;          ///< two-sided, df = residual df
  double ci_low = 0.0;     ///< estimate -+ t_{1-(1-confidence)/2, df} std_error
  double ci_high = 0.0;
};

/// The tests of every coefficient of a fit, with intervals at `confidence` (such as 0.95).
std::vector<CoefficientTest> coefficient_tests(const LeastSquaresFit& fit, double confidence);

/// What one run says about the fit.
struct RunDiagnostics {
  double fitted = 0.0;                ///< X b at the run
  double residual = 0.0;              ///< y - fitted
  double leverage = 0.0;              ///< h_ii
  double studentised_residual = 0.0;  ///< internally: e_i / sqrt(MS_residual (1 - h_ii)) (rstandard)
  double externally_studentised_residual = 0.0;  ///< with run i left out of sigma (rstudent)
  double cooks_distance = 0.0;                   ///< r_i^2 h_ii / (p (1 - h_ii))
};

/// The diagnostics of every run; a run with leverage 1 gets NaN studentised residuals and Cook's distance.
std::vector<RunDiagnostics> run_diagnostics(const LeastSquaresFit& fit);

}  // namespace ballast::stats

#include "stats/diagnostics.hpp"

#include <cmath>
#include <limits>

#include "stats/distributions.hpp"

namespace ballast::stats {

std::vector<CoefficientTest> coefficient_tests(const LeastSquaresFit& fit, double confidence) {
  const double residual_ms = fit.residual_ss / fit.residual_df;
  const double critical = t_quantile(1.0 - 0.5 * (1.0 - confidence), fit.residual_df);
  std::vector<CoefficientTest> tests;
  for (Eigen::Index j = 0; j < fit.coefficients.size(); ++j) {
    CoefficientTest test;
    test.estimate = fit.coefficients[j];
    test.std_error = std::sqrt(residual_ms * fit.xtx_inverse(j, j));
    test.t = test.estimate / test.std_error;
    test.p = t_two_sided_p(test.t, fit.residual_df);
    test.ci_low = test.estimate - critical * test.std_error;
    test.ci_high = test.estimate + critical * test.std_error;
    tests.push_back(test);
  }
  return tests;
}

std::vector<RunDiagnostics> run_diagnostics(const LeastSquaresFit& fit) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double p = static_cast<double>(fit.coefficients.size());
  const double df = fit.residual_df;
  const double residual_ms = fit.residual_ss / df;
  std::vector<RunDiagnostics> runs;
  for (Eigen::Index i = 0; i < fit.residuals.size(); ++i) {
    RunDiagnostics run;
    run.fitted = fit.fitted[i];
    run.residual = fit.residuals[i];
    run.leverage = fit.leverage[i];
    const double room = 1.0 - run.leverage;
    if (room > 1e-10) {
      const double r = run.residual / std::sqrt(residual_ms * room);
      run.studentised_residual = r;
      // Montgomery Eq. 10.43 rewritten with r_i: t_i = r_i sqrt((n - p - 1) / (n - p - r_i^2)).
      run.externally_studentised_residual = df > 1.0 ? r * std::sqrt((df - 1.0) / (df - r * r)) : kNaN;
      run.cooks_distance = r * r * run.leverage / (p * room);
    } else {
      run.studentised_residual = run.externally_studentised_residual = run.cooks_distance = kNaN;
    }
    runs.push_back(run);
  }
  return runs;
}

}  // namespace ballast::stats

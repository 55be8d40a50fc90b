#include "stats/anova.hpp"

#include <cmath>
#include <limits>

#include "stats/distributions.hpp"

namespace ballast::stats {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

AnovaRow row(double ss, int df) {
  AnovaRow r;
  r.ss = ss;
  r.df = df;
  r.ms = df > 0 ? ss / df : kNaN;
  return r;
}

/// Row with F against `error` and its p-value.
AnovaRow tested_row(double ss, int df, const AnovaRow& error) {
  AnovaRow r = row(ss, df);
  if (df > 0 && error.df > 0) {
    r.f = r.ms / error.ms;
    r.p = f_upper_tail(r.f, df, error.df);
  }
  return r;
}

}  // namespace

const char* sum_of_squares_name(SumOfSquares sums) {
  return sums == SumOfSquares::Partial ? "partial (Type III)" : "sequential (Type I)";
}

std::vector<std::vector<std::size_t>> replicate_groups(const Eigen::MatrixXd& points) {
  const Eigen::Index n = points.rows();
  Eigen::VectorXd tolerance(points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    const double range = n > 0 ? points.col(j).maxCoeff() - points.col(j).minCoeff() : 0.0;
    tolerance[j] = 1e-9 * (range > 0.0 ? range : 1.0);
  }
  std::vector<int> group_of(static_cast<std::size_t>(n), -1);
  std::vector<std::vector<std::size_t>> groups;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (group_of[static_cast<std::size_t>(i)] >= 0) continue;
    std::vector<std::size_t> group{static_cast<std::size_t>(i)};
    for (Eigen::Index k = i + 1; k < n; ++k) {
      if (group_of[static_cast<std::size_t>(k)] < 0 &&
          ((points.row(i) - points.row(k)).cwiseAbs().transpose().array() <= tolerance.array()).all()) {
        group.push_back(static_cast<std::size_t>(k));
        group_of[static_cast<std::size_t>(k)] = static_cast<int>(groups.size());
      }
    }
    if (group.size() >= 2) groups.push_back(std::move(group));
  }
  return groups;
}

Anova analysis_of_variance(const LeastSquaresFit& fit, const Eigen::VectorXd& y,
                           const std::vector<std::vector<std::size_t>>& replicates, SumOfSquares sums) {
  const Eigen::Index n = y.size(), p = fit.coefficients.size();
  Anova anova;
  anova.sums = sums;
  anova.residual = row(fit.residual_ss, fit.residual_df);
  const double total_ss = (y.array() - y.mean()).square().sum();
  anova.total = row(total_ss, static_cast<int>(n - 1));
  anova.total.ms = kNaN;
  anova.model = tested_row(total_ss - fit.residual_ss, static_cast<int>(p - 1), anova.residual);
  for (Eigen::Index j = 1; j < p; ++j) {
    const double ss = sums == SumOfSquares::Partial
                          ? fit.coefficients[j] * fit.coefficients[j] / fit.xtx_inverse(j, j)
                          : fit.effects[j] * fit.effects[j];
    anova.terms.push_back(tested_row(ss, 1, anova.residual));
  }

  double pure_ss = 0.0;
  int pure_df = 0;
  for (const auto& group : replicates) {
    double mean = 0.0;
    for (std::size_t i : group) mean += y[static_cast<Eigen::Index>(i)];
    mean /= static_cast<double>(group.size());
    for (std::size_t i : group) pure_ss += std::pow(y[static_cast<Eigen::Index>(i)] - mean, 2);
    pure_df += static_cast<int>(group.size()) - 1;
  }
  if (pure_df > 0) {
    anova.pure_error = row(pure_ss, pure_df);
    const int lack_df = fit.residual_df - pure_df;
    if (lack_df > 0) anova.lack_of_fit = tested_row(fit.residual_ss - pure_ss, lack_df, *anova.pure_error);
  }
  return anova;
}

double adequate_precision(const Eigen::VectorXd& fitted, std::size_t parameters, double residual_ms) {
  const double n = static_cast<double>(fitted.size());
  return (fitted.maxCoeff() - fitted.minCoeff()) /
         std::sqrt(static_cast<double>(parameters) * residual_ms / n);
}

FitStatistics fit_statistics(const LeastSquaresFit& fit, const Eigen::VectorXd& y) {
  const double n = static_cast<double>(y.size());
  const double p = static_cast<double>(fit.coefficients.size());
  const double total_ss = (y.array() - y.mean()).square().sum();
  const double residual_ms = fit.residual_ss / fit.residual_df;
  FitStatistics s;
  s.r2 = 1.0 - fit.residual_ss / total_ss;
  s.adj_r2 = 1.0 - residual_ms / (total_ss / (n - 1.0));
  s.press = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double room = 1.0 - fit.leverage[i];
    s.press = room > 1e-10 ? s.press + std::pow(fit.residuals[i] / room, 2) : kNaN;
  }
  s.pred_r2 = 1.0 - s.press / total_ss;
  s.sd = std::sqrt(residual_ms);
  s.mean = y.mean();
  s.cv_pct = 100.0 * s.sd / s.mean;
  s.adequate_precision = adequate_precision(fit.fitted, static_cast<std::size_t>(p), residual_ms);
  return s;
}

}  // namespace ballast::stats

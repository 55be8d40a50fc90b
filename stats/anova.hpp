#pragma once
/// The analysis of variance of a least-squares fit as Design-Expert and R report it: model, per-term sums of
/// squares (partial, Type III, as R's drop1; or sequential, Type I, as R's anova), residual split into lack
/// of fit and pure error, total; and the summary statistics beside it (Montgomery, Design and Analysis of
/// Experiments, 8th ed., sections 10.3-10.6 and 11.3).
#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <vector>

#include "stats/regression.hpp"

namespace ballast::stats {

/// Which sum of squares a term gets.
enum class SumOfSquares {
  Partial,     ///< Type III: the rise in residual SS when the term alone is dropped, b_j^2 / [(X'X)^-1]_jj
  Sequential,  ///< Type I: the fall in residual SS when the term is added after the terms before it
};

/// "partial (Type III)" or "sequential (Type I)".
const char* sum_of_squares_name(SumOfSquares sums);

/// One line of an ANOVA table; f and p are NaN where the table leaves them empty.
struct AnovaRow {
  double ss = 0.0;                                      ///< sum of squares
  int df = 0;                                           ///< degrees of freedom
  double ms = 0.0;                                      ///< mean square ss / df
  double f = std::numeric_limits<double>::quiet_NaN();  ///< F against the residual (lack of fit: pure error)
  double p = std::numeric_limits<double>::quiet_NaN();  ///< P(F > f)
};

/// An ANOVA table. Every F is tested against the residual mean square, lack of fit against pure error.
struct Anova {
  SumOfSquares sums = SumOfSquares::Partial;  ///< which sums the term rows hold
  AnovaRow model;                             ///< SS of the fit about the mean, df = terms - 1
  std::vector<AnovaRow> terms;                ///< one per column after the intercept, in the fit's order
  AnovaRow residual;                          ///< error SS and df
  std::optional<AnovaRow> lack_of_fit;  ///< residual minus pure error, when both have degrees of freedom
  std::optional<AnovaRow> pure_error;   ///< within replicated settings, when some setting is replicated
  AnovaRow total;                       ///< corrected total SS, df = runs - 1
};

/// Groups of runs made at the same settings (rows of `points` equal to 1e-9 of each column's range); only
/// groups of two or more runs are returned.
std::vector<std::vector<std::size_t>> replicate_groups(const Eigen::MatrixXd& points);

/// The ANOVA of a fit whose first column is the intercept.
Anova analysis_of_variance(const LeastSquaresFit& fit, const Eigen::VectorXd& y,
                           const std::vector<std::vector<std::size_t>>& replicates, SumOfSquares sums);

/// Design-Expert's fit statistics (Montgomery section 10.6; Design-Expert's "Fit Statistics" panel).
struct FitStatistics {
  double r2 = 0.0;       ///< SS_model / SS_total
  double adj_r2 = 0.0;   ///< 1 - (SS_residual / df_residual) / (SS_total / df_total)
  double pred_r2 = 0.0;  ///< 1 - PRESS / SS_total (NaN when a run has leverage 1)
  double press = 0.0;    ///< sum of (e_i / (1 - h_i))^2, the leave-one-out residuals
  double sd = 0.0;       ///< sqrt(MS_residual)
  double mean = 0.0;     ///< mean response
  double cv_pct = 0.0;   ///< 100 sd / mean
  double adequate_precision =
      0.0;  ///< (max - min fitted) / sqrt(p MS_residual / n), p counting the intercept
};

/// Design-Expert's adequate precision: the range of the predictions at the runs over the square root of their
/// average variance, which is sigma^2 trace(H) / n = p sigma^2 / n (p parameters counting the intercept).
double adequate_precision(const Eigen::VectorXd& fitted, std::size_t parameters, double residual_ms);

/// The statistics of a fit with an intercept.
FitStatistics fit_statistics(const LeastSquaresFit& fit, const Eigen::VectorXd& y);

}  // namespace ballast::stats

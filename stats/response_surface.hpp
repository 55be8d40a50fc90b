#pragma once
/// A response-surface fit as a statistician reports it: a term list fitted by least squares in coded or
/// actual units, its coefficients in both, the ANOVA, fit statistics, coefficient tests, run diagnostics and
/// the warnings (hierarchy, coding, leverage) a reader needs.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stats/anova.hpp"
#include "stats/diagnostics.hpp"
#include "stats/factor.hpp"
#include "stats/fitted_model.hpp"
#include "stats/regression.hpp"
#include "stats/term.hpp"

namespace ballast::stats {

/// Measured runs: factor settings in actual units and one response.
struct ResponseData {
  std::string response_name;    ///< the response column
  std::vector<Factor> factors;  ///< their limits define the coding
  Eigen::MatrixXd actual;       ///< rows: runs, columns: factors
  Eigen::VectorXd response;     ///< one per run
};

/// Checks shapes and finite values; throws InputError naming the run and column.
void validate_data(const ResponseData& data);

/// How to fit and report.
struct AnalysisOptions {
  Coding coding = Coding::Coded;              ///< units of the least-squares fit and its ANOVA
  SumOfSquares sums = SumOfSquares::Partial;  ///< per-term sums of squares (Design-Expert's default)
  double confidence = 0.95;                   ///< of coefficient intervals
};

/// The fitted polynomial written in one coding, with standard errors (from the covariance, carried over
/// linearly when the fit was made in the other coding).
struct PolynomialForm {
  std::vector<Term> terms;       ///< in model order
  Eigen::VectorXd coefficients;  ///< one per term
  Eigen::VectorXd std_errors;    ///< one per term
};

/// What the same terms fitted in the other coding give: for a non-hierarchical set a different model.
struct CodingComparison {
  Coding coding = Coding::Coded;           ///< the other coding
  bool estimable = false;                  ///< whether the terms are estimable in that coding
  double r2 = 0.0;                         ///< its R^2
  double largest_fitted_difference = 0.0;  ///< max over runs of |fitted here - fitted there|
};

/// Everything a fit reports.
struct ResponseSurfaceFit {
  FittedModel model;              ///< for prediction (FIT.json)
  LeastSquaresFit least_squares;  ///< the decomposition's results
  Anova anova;                    ///< in model.coding
  FitStatistics statistics;
  std::vector<CoefficientTest> tests;  ///< per term of model.terms, in model.coding
  std::vector<RunDiagnostics> runs;
  PolynomialForm coded;                               ///< the fitted surface in coded units
  PolynomialForm actual;                              ///< the same surface in actual units
  std::vector<std::pair<Term, Term>> hierarchy_gaps;  ///< (term, contained term missing from the model)
  std::optional<CodingComparison> other_coding;       ///< set when the term set is not hierarchical
  std::vector<std::string> warnings;
};

/// `terms` with the intercept first (added if missing), the rest in the given order.
std::vector<Term> with_intercept(const std::vector<Term>& terms);

/// Fits `terms` (the intercept is added if missing; Type I sums follow the given order) to the data. Throws
/// InputError when a term uses a factor the data lacks, when there are not more runs than terms, or when the
/// terms are not estimable together on these runs (naming the aliased terms and what they equal).
ResponseSurfaceFit fit_response_surface(const ResponseData& data, const std::vector<Term>& terms,
                                        const AnalysisOptions& options);

}  // namespace ballast::stats

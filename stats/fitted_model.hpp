#pragma once
/// A fitted response surface: the polynomial, its coding and what prediction intervals need (Montgomery,
/// Design and Analysis of Experiments, 8th ed., Eq. 10.38-10.40).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "stats/factor.hpp"
#include "stats/term.hpp"

namespace ballast::stats {

/// The polynomial y = sum b_j term_j(x), x in `coding`, with sigma^2 and (X'X)^-1 of its fit.
struct FittedModel {
  std::string response;           ///< name of the response column
  std::vector<Factor> factors;    ///< the factors and the limits that define the coding
  Coding coding = Coding::Coded;  ///< units the terms are evaluated in
  std::vector<Term> terms;        ///< intercept first
  Eigen::VectorXd coefficients;   ///< one per term, in `coding`
  Eigen::MatrixXd xtx_inverse;    ///< (X'X)^-1 of the fit, in `coding`
  double residual_ms = 0.0;       ///< sigma^2 estimate
  int residual_df = 0;            ///< its degrees of freedom

  /// The prediction at a setting in actual units.
  double predict(const Eigen::VectorXd& actual) const;
  /// The prediction at a setting in coded units.
  double predict_coded(const Eigen::VectorXd& coded) const;
  /// The gradient of the prediction with respect to the coded settings.
  Eigen::VectorXd gradient_coded(const Eigen::VectorXd& coded) const;
  /// x0' (X'X)^-1 x0 at a setting in actual units: the variance of the fitted mean there over sigma^2.
  double variance_factor(const Eigen::VectorXd& actual) const;
};

/// Checks that a model's parts agree (sizes, finite numbers, intercept first, a symmetric matrix, terms
/// within the factors); throws InputError naming the part.
void validate_model(const FittedModel& model);

/// A prediction and its intervals.
struct Prediction {
  double value = 0.0;                  ///< the predicted response
  double ci_low = 0.0, ci_high = 0.0;  ///< confidence interval of the mean response (Montgomery Eq. 10.38)
  double pi_low = 0.0, pi_high = 0.0;  ///< prediction interval of one new run (Montgomery Eq. 10.40)
};

/// The prediction at a setting in actual units with intervals at `confidence` (such as 0.95).
Prediction predict_with_intervals(const FittedModel& model, const Eigen::VectorXd& actual, double confidence);

}  // namespace ballast::stats

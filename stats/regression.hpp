#pragma once
/// Ordinary least squares through a Householder QR decomposition X = Q R (Golub & Van Loan, Matrix
/// Computations, 4th ed., section 5.3), the way R's lm computes it.
#include <Eigen/Dense>

namespace ballast::stats {

/// A least-squares fit of y on the columns of X, and what ANOVA and diagnostics need from it.
struct LeastSquaresFit {
  Eigen::VectorXd coefficients;  ///< b minimising |y - X b|
  Eigen::MatrixXd xtx_inverse;   ///< (X'X)^-1 = R^-1 R^-T: coefficient covariance / sigma^2
  Eigen::VectorXd fitted;        ///< X b
  Eigen::VectorXd residuals;     ///< y - X b
  Eigen::VectorXd leverage;  ///< diagonal of the hat matrix X (X'X)^-1 X' (row norms of Q's first p columns)
  Eigen::VectorXd effects;   ///< first p entries of Q'y: effects[j]^2 is column j's sequential sum of squares
  double residual_ss = 0.0;  ///< |y - X b|^2
  int residual_df = 0;       ///< runs - columns
};

/// Fits y on X (runs x columns, full column rank, more runs than columns: the caller checks with
/// split_estimable). Throws InputError when the shapes disagree or there are not more runs than columns.
LeastSquaresFit fit_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);

}  // namespace ballast::stats

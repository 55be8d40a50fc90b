#include "stats/regression.hpp"

#include <string>

#include "stats/errors.hpp"

namespace ballast::stats {

LeastSquaresFit fit_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::Index n = x.rows(), p = x.cols();
  if (y.size() != n) throw InputError("least squares: response and design matrix have different run counts");
  if (p < 1 || n <= p) {
    throw InputError("least squares: " + std::to_string(p) + " terms need more than " + std::to_string(p) +
                     " runs, there are " + std::to_string(n));
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
  const Eigen::VectorXd qty = qr.householderQ().transpose() * y;

  LeastSquaresFit fit;
  fit.coefficients = r.triangularView<Eigen::Upper>().solve(qty.head(p));
  const Eigen::MatrixXd r_inverse = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  fit.xtx_inverse = r_inverse * r_inverse.transpose();
  fit.fitted = x * fit.coefficients;
  fit.residuals = y - fit.fitted;
  const Eigen::MatrixXd q_thin = qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
  fit.leverage = q_thin.rowwise().squaredNorm();
  fit.effects = qty.head(p);
  fit.residual_ss = fit.residuals.squaredNorm();
  fit.residual_df = static_cast<int>(n - p);
  return fit;
}

}  // namespace ballast::stats

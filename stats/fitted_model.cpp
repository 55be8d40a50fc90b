#include "stats/fitted_model.hpp"

#include <cmath>

#include "stats/distributions.hpp"
#include "stats/errors.hpp"

namespace ballast::stats {

namespace {

Eigen::VectorXd coded_point(const std::vector<Factor>& factors, const Eigen::VectorXd& actual) {
  Eigen::VectorXd coded(actual.size());
  for (Eigen::Index i = 0; i < actual.size(); ++i)
    coded[i] = factors[static_cast<std::size_t>(i)].to_coded(actual[i]);
  return coded;
}

Eigen::VectorXd actual_point(const std::vector<Factor>& factors, const Eigen::VectorXd& coded) {
  Eigen::VectorXd actual(coded.size());
  for (Eigen::Index i = 0; i < coded.size(); ++i)
    actual[i] = factors[static_cast<std::size_t>(i)].to_actual(coded[i]);
  return actual;
}

Eigen::VectorXd term_row(const std::vector<Term>& terms, const Eigen::VectorXd& point) {
  Eigen::VectorXd row(static_cast<Eigen::Index>(terms.size()));
  for (std::size_t j = 0; j < terms.size(); ++j) row[static_cast<Eigen::Index>(j)] = terms[j].evaluate(point);
  return row;
}

}  // namespace

double FittedModel::predict(const Eigen::VectorXd& actual) const {
  const Eigen::VectorXd point = coding == Coding::Coded ? coded_point(factors, actual) : actual;
  return term_row(terms, point).dot(coefficients);
}

double FittedModel::predict_coded(const Eigen::VectorXd& coded) const {
  const Eigen::VectorXd point = coding == Coding::Coded ? coded : actual_point(factors, coded);
  return term_row(terms, point).dot(coefficients);
}

Eigen::VectorXd FittedModel::gradient_coded(const Eigen::VectorXd& coded) const {
  const Eigen::VectorXd point = coding == Coding::Coded ? coded : actual_point(factors, coded);
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(coded.size());
  for (std::size_t j = 0; j < terms.size(); ++j) {
    for (Eigen::Index i = 0; i < coded.size(); ++i) {
      const int power = terms[j].powers[static_cast<std::size_t>(i)];
      if (power == 0) continue;
      // d/dx_i of x_i^p * rest = p x_i^(p-1) * rest.
      Term lowered = terms[j];
      lowered.powers[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(power - 1);
      gradient[i] += coefficients[static_cast<Eigen::Index>(j)] * power * lowered.evaluate(point);
    }
  }
  // Chain rule: d/dc = h d/dx when the terms are in actual units.
  if (coding == Coding::Actual) {
    for (Eigen::Index i = 0; i < coded.size(); ++i)
      gradient[i] *= factors[static_cast<std::size_t>(i)].half_range();
  }
  return gradient;
}

double FittedModel::variance_factor(const Eigen::VectorXd& actual) const {
  const Eigen::VectorXd point = coding == Coding::Coded ? coded_point(factors, actual) : actual;
  const Eigen::VectorXd row = term_row(terms, point);
  return row.dot(xtx_inverse * row);
}

void validate_model(const FittedModel& model) {
  validate_factors(model.factors);
  const auto p = static_cast<Eigen::Index>(model.terms.size());
  if (p == 0 || !model.terms.front().is_intercept())
    throw InputError("terms: the first term must be the intercept 1");
  for (const Term& term : model.terms) {
    if (term.factors_used() > model.factors.size()) {
      throw InputError("terms: '" + term_name(term) + "' uses a factor that is not among the factors");
    }
  }
  if (model.coefficients.size() != p) throw InputError("coefficients: one per term is needed");
  if (model.xtx_inverse.rows() != p || model.xtx_inverse.cols() != p) {
    throw InputError("xtx_inverse: a square matrix with one row per term is needed");
  }
  if (!model.coefficients.allFinite() || !model.xtx_inverse.allFinite()) {
    throw InputError("coefficients and xtx_inverse must be finite numbers");
  }
  if (!model.xtx_inverse.isApprox(model.xtx_inverse.transpose(), 1e-9)) {
    throw InputError("xtx_inverse: the matrix must be symmetric");
  }
  if (!(model.residual_ms >= 0.0) || !std::isfinite(model.residual_ms)) {
    throw InputError("residual_ms: must be a finite number >= 0");
  }
  if (model.residual_df < 1) throw InputError("residual_df: must be at least 1");
}

Prediction predict_with_intervals(const FittedModel& model, const Eigen::VectorXd& actual,
                                  double confidence) {
  Prediction prediction;
  prediction.value = model.predict(actual);
  const double critical = t_quantile(1.0 - 0.5 * (1.0 - confidence), model.residual_df);
  const double factor = model.variance_factor(actual);
  const double mean_half = critical * std::sqrt(model.residual_ms * factor);
  const double new_half = critical * std::sqrt(model.residual_ms * (1.0 + factor));
  prediction.ci_low = prediction.value - mean_half;
  prediction.ci_high = prediction.value + mean_half;
  prediction.pi_low = prediction.value - new_half;
  prediction.pi_high = prediction.value + new_half;
  return prediction;
}

}  // namespace ballast::stats

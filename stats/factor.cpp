#include "stats/factor.hpp"

#include <cmath>
#include <sstream>

#include "stats/errors.hpp"

namespace ballast::stats {

namespace {

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

}  // namespace

const char* coding_name(Coding coding) { return coding == Coding::Coded ? "coded" : "actual"; }

std::string factor_letter(std::size_t index) {
  if (index >= 26) throw InputError("at most 26 factors (A to Z) are supported");
  return std::string(1, static_cast<char>('A' + index));
}

std::vector<Factor> make_factors(const std::vector<double>& low, const std::vector<double>& high,
                                 const std::vector<std::string>& names) {
  if (low.size() != high.size() || (!names.empty() && names.size() != low.size())) {
    throw InputError("factors: as many low limits, high limits and names are needed");
  }
  std::vector<Factor> factors;
  for (std::size_t i = 0; i < low.size(); ++i) {
    Factor factor;
    factor.letter = factor_letter(i);
    factor.name = names.empty() || names[i].empty() ? factor.letter : names[i];
    factor.low = low[i];
    factor.high = high[i];
    factors.push_back(factor);
  }
  validate_factors(factors);
  return factors;
}

void validate_factors(const std::vector<Factor>& factors) {
  if (factors.empty()) throw InputError("factors: at least one factor is needed");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const Factor& factor = factors[i];
    if (factor.letter != factor_letter(i)) {
      throw InputError("factor " + std::to_string(i + 1) + ": letter must be " + factor_letter(i) +
                       ", not '" + factor.letter + "'");
    }
    if (!std::isfinite(factor.low) || !std::isfinite(factor.high)) {
      throw InputError("factor " + factor.letter + ": limits must be finite numbers");
    }
    if (!(factor.low < factor.high)) {
      throw InputError("factor " + factor.letter + ": low limit " + number_text(factor.low) +
                       " must be below the high limit " + number_text(factor.high));
    }
  }
}

Eigen::MatrixXd to_coded(const std::vector<Factor>& factors, const Eigen::MatrixXd& actual) {
  Eigen::MatrixXd coded(actual.rows(), actual.cols());
  for (Eigen::Index j = 0; j < actual.cols(); ++j) {
    for (Eigen::Index i = 0; i < actual.rows(); ++i) coded(i, j) = factors[j].to_coded(actual(i, j));
  }
  return coded;
}

Eigen::MatrixXd to_actual(const std::vector<Factor>& factors, const Eigen::MatrixXd& coded) {
  Eigen::MatrixXd actual(coded.rows(), coded.cols());
  for (Eigen::Index j = 0; j < coded.cols(); ++j) {
    for (Eigen::Index i = 0; i < coded.rows(); ++i) actual(i, j) = factors[j].to_actual(coded(i, j));
  }
  return actual;
}

Eigen::MatrixXd points_in(Coding coding, const std::vector<Factor>& factors, const Eigen::MatrixXd& actual) {
  return coding == Coding::Coded ? to_coded(factors, actual) : actual;
}

void check_within_limits(const std::vector<Factor>& factors, const Eigen::VectorXd& actual,
                         const std::string& what) {
  for (std::size_t j = 0; j < factors.size(); ++j) {
    const Factor& factor = factors[j];
    const double slack = 1e-9 * (factor.high - factor.low);
    const double value = actual[static_cast<Eigen::Index>(j)];
    if (!std::isfinite(value) || value < factor.low - slack || value > factor.high + slack) {
      throw InputError(what + ": factor " + factor.letter + " = " + number_text(value) +
                       " is outside its limits [" + number_text(factor.low) + ", " +
                       number_text(factor.high) + "]");
    }
  }
}

}  // namespace ballast::stats

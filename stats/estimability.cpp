#include "stats/estimability.hpp"

#include <cmath>
#include <cstdio>

namespace ballast::stats {

EstimableSplit split_estimable(const std::vector<Term>& terms, const Eigen::MatrixXd& points) {
  EstimableSplit split;
  const Eigen::MatrixXd all = model_matrix(terms, points);
  Eigen::MatrixXd kept(points.rows(), 0);
  for (std::size_t j = 0; j < terms.size(); ++j) {
    const Eigen::VectorXd column = all.col(static_cast<Eigen::Index>(j));
    const double norm = column.norm();
    Alias alias{terms[j], false, {}};
    if (norm == 0.0) {
      alias.zero_at_every_run = true;
      split.aliased.push_back(alias);
      continue;
    }
    if (kept.cols() > 0) {
      const Eigen::VectorXd weights = kept.colPivHouseholderQr().solve(column);
      if ((column - kept * weights).norm() <= kAliasTolerance * norm) {
        const double largest = weights.cwiseAbs().maxCoeff();
        for (Eigen::Index w = 0; w < weights.size(); ++w) {
          if (std::fabs(weights[w]) > 1e-9 * largest) {
            alias.combination.emplace_back(split.estimable[static_cast<std::size_t>(w)], weights[w]);
          }
        }
        split.aliased.push_back(alias);
        continue;
      }
    }
    kept.conservativeResize(Eigen::NoChange, kept.cols() + 1);
    kept.col(kept.cols() - 1) = column;
    split.estimable.push_back(terms[j]);
  }
  return split;
}

std::string describe(const Alias& alias) {
  const std::string name = term_name(alias.term);
  if (alias.zero_at_every_run) return name + " is zero at every run";
  std::string text = name + " = ";
  bool first = true;
  for (const auto& [term, weight] : alias.combination) {
    if (first) {
      if (weight < 0) text += "-";
    } else {
      text += weight < 0 ? " - " : " + ";
    }
    first = false;
    char number[32];
    std::snprintf(number, sizeof number, "%.6g", std::fabs(weight));
    if (term.is_intercept()) {
      text += number;
    } else if (std::fabs(std::fabs(weight) - 1.0) < 1e-9) {
      text += term_name(term);
    } else {
      text += std::string(number) + " " + term_name(term);
    }
  }
  return text;
}

}  // namespace ballast::stats

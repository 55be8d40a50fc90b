#pragma once
/// One fitted polynomial written in coded or in actual units. Substituting x_coded = (x - centre) /
/// half_range (or back) is linear in the coefficients, so it is a matrix; a hierarchical term set maps onto
/// itself, a non-hierarchical one needs extra terms in the other coding.
#include <Eigen/Dense>
#include <vector>

#include "stats/factor.hpp"
#include "stats/term.hpp"

namespace ballast::stats {

/// The linear map from coefficients of a term list in one coding to those of the same polynomial in the
/// other: other_coefficients = matrix * coefficients, over `terms` (every term with a non-zero row, in model
/// order).
struct CodingMap {
  std::vector<Term> terms;  ///< the terms of the polynomial in the other coding
  Eigen::MatrixXd matrix;   ///< rows: `terms`, columns: the input terms
};

/// The map from coefficients of `terms` in coding `from` to the other coding, by the binomial expansion of
/// ((x - m) / h)^p (coded to actual) or (m + h c)^p (actual to coded) factor by factor.
CodingMap coding_map(const std::vector<Term>& terms, const std::vector<Factor>& factors, Coding from);

}  // namespace ballast::stats

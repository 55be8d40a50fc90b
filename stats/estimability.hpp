#pragma once
/// Which terms a set of runs can estimate: a term whose column is a linear combination of the columns before
/// it is aliased with them and cannot be estimated beside them (on a Box-Behnken design ABC is zero at every
/// run, A3 equals A, and A2B2 = (A2 + B2 - C2) / 2).
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "stats/term.hpp"

namespace ballast::stats {

/// A term that cannot be estimated beside earlier ones, and the combination of them it equals at every run.
struct Alias {
  Term term;                                         ///< the term that cannot be estimated
  bool zero_at_every_run = false;                    ///< the term's column is 0 at every run
  std::vector<std::pair<Term, double>> combination;  ///< term = sum of weight * earlier term, at every run
};

/// The terms split into those estimable together and those aliased with earlier ones.
struct EstimableSplit {
  std::vector<Term> estimable;  ///< in the given order
  std::vector<Alias> aliased;   ///< in the given order
};

/// Relative size below which a column counts as a combination of the earlier ones: |residual| <= tolerance *
/// |column|, the tolerance R's lm uses for its QR decomposition (1e-7).
inline constexpr double kAliasTolerance = 1e-7;

/// Walks the terms in the given order (put lower-order terms first) and keeps each one whose column at
/// `points` (rows: runs, columns: factors, in the coding of the fit) is not a combination of the columns kept
/// before it; the others are returned with the combination they equal.
EstimableSplit split_estimable(const std::vector<Term>& terms, const Eigen::MatrixXd& points);

/// "ABC is zero at every run", "A3 = A", "A2B2 = 0.5 A2 + 0.5 B2 - 0.5 C2".
std::string describe(const Alias& alias);

}  // namespace ballast::stats

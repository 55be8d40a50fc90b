#pragma once
/// Backward elimination of terms (Montgomery, Design and Analysis of Experiments, 8th ed., section 10.3.3;
/// Design-Expert's "backward" model reduction): from a candidate set cut to what the runs can estimate, drop
/// the least significant term (largest partial-F p-value) until every remaining one has p < alpha.
#include <vector>

#include "stats/estimability.hpp"
#include "stats/factor.hpp"
#include "stats/response_surface.hpp"
#include "stats/term.hpp"

namespace ballast::stats {

/// How to eliminate.
struct SelectionOptions {
  double alpha = 0.1;     ///< keep terms with p < alpha (the seed paper's 0.1)
  bool hierarchy = true;  ///< never drop a term that a kept term contains (A while AB stays)
  Coding coding =
      Coding::Coded;  ///< units of the fits; with hierarchy on the choice does not change the path
};

/// One elimination.
struct EliminationStep {
  Term removed;    ///< the term dropped
  double f = 0.0;  ///< its partial F when it was dropped
  double p = 0.0;  ///< its p-value then
};

/// The record of a selection.
struct SelectionResult {
  SelectionOptions options;            ///< the choices the selection was made with
  std::vector<Term> candidates;        ///< as given, intercept first
  std::vector<Alias> alias_drops;      ///< candidates cut first because the runs cannot estimate them
  std::vector<EliminationStep> steps;  ///< in order
  std::vector<Term>
      kept_for_hierarchy;   ///< final terms with p >= alpha, kept because a kept term contains them
  std::vector<Term> terms;  ///< the selected model, intercept first
};

/// Runs backward elimination over `candidates` (the intercept is added if missing and never dropped; list
/// lower-order terms first, as polynomial_terms does, so that aliased higher-order terms are the ones cut).
/// Throws InputError when alpha is not in (0, 1) or the estimable candidates leave no error degrees of
/// freedom.
SelectionResult backward_elimination(const ResponseData& data, const std::vector<Term>& candidates,
                                     const SelectionOptions& options);

}  // namespace ballast::stats

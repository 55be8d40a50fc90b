#pragma once
/// A response-surface fit as a readable text report (`ballast fit --table`): the ANOVA table, fit statistics,
/// coefficients with intervals, the equations in coded and actual units, the selection steps and warnings.
#include <optional>
#include <string>

#include "stats/response_surface.hpp"
#include "stats/selection.hpp"

namespace ballast::stats {

/// The report of a fit (and of the selection that chose its terms, when there was one).
std::string format_report(const ResponseSurfaceFit& fit, const std::optional<SelectionResult>& selection,
                          double confidence);

}  // namespace ballast::stats

#pragma once
/// The residual analysis as JSON, for `ballast loop --json`, the service and the job page.
#include <nlohmann/json.hpp>

#include "loop/predictions.hpp"
#include "loop/residuals.hpp"

namespace ballast::loop {

/// The conditions (names, covariates, measured and predicted observables), the residuals, the family of
/// tests with their Holm-adjusted p-values and detectable sizes, the verdict and the notes.
nlohmann::json report_json(const LoopInput& input, const ResidualReport& report);

}  // namespace ballast::loop

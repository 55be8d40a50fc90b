#pragma once
/// A job's runs as one CSV table (one row per run), in a form that R's read.csv and Design-Expert's import
/// read: factor columns named by their letters in actual units, then the responses; the run's stored
/// result supplies the measurements. `ballast fit TABLE.csv --response angle_of_repose_deg` reads it as it
/// is.
#include <string>
#include <vector>

#include "jobs/job_types.hpp"

namespace ballast::jobs {

/// The header and rows; `results` holds each run's stored result JSON text ("" where it has none), in the
/// order of `runs`. Empty cells mark what a run does not have (no heap, not finished, not a design run).
std::string run_table_csv(const JobRow& job, const std::vector<RunRow>& runs,
                          const std::vector<std::string>& results);

}  // namespace ballast::jobs

#pragma once
/// The API's JSON for jobs, runs and the service's health (the shapes schemas/openapi.json describes).
#include <nlohmann/json.hpp>
#include <vector>

#include "jobs/service.hpp"

namespace ballast::server {

/// The URL path of a job ("/api/v1/jobs/7").
std::string job_path(std::int64_t id);
/// The URL path of a run.
std::string run_path(std::int64_t id);

/// A job: state, stage, progress (runs done / total and the running runs' estimated simulated-time
/// fraction), timestamps, error and result; with `detailed` also the full request.
nlohmann::json job_json(const jobs::JobRow& job, const std::vector<jobs::RunRow>& runs,
                        const std::vector<jobs::RunningRun>& running, bool detailed);
/// A run without its inputs and result, for run lists.
nlohmann::json run_summary_json(const jobs::RunRow& run);
/// A run with its full input, design point, result (angles and measurements) and engine version.
nlohmann::json run_json(const jobs::RunRow& run, const std::string& result,
                        const std::vector<jobs::RunningRun>& running);

}  // namespace ballast::server

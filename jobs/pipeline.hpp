#pragma once
/// The stages of a job as pure functions of its request and finished runs: which runs to make, the fitted
/// surface and optimum of a calibration's design stage, and the verification report. No threads, no store:
/// the service (service.hpp) calls these inside the transaction that records a stage's last run.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "jobs/job_request.hpp"
#include "jobs/job_types.hpp"
#include "jobs/store.hpp"

namespace ballast::jobs {

/// The first stage's name: "single" (repose), "verification" or "design" (calibration).
std::string first_stage(JobKind kind);
/// The runs of the first stage: one run, the verification repeats, or the randomised design with its
/// replicates (each replicate of a point a different seed).
std::vector<RunPlan> first_stage_runs(const JobRequest& request);
/// Every run the job will make (design and verification) for progress reports.
std::int64_t planned_run_count(const JobRequest& request);

/// What the design stage produced: the surface to store and the parameters to verify.
struct CalibrationAnalysis {
  SurfaceRow surface;
  nlohmann::json best_parameters;  ///< all three contact parameters, the factors at the optimum
  nlohmann::json summary;          ///< the job's result so far: optimum, fit statistics, warnings
};

/// Fits the surface with term selection to the design runs that measured a heap, optimises to the target
/// and reports the seed-to-seed spread of replicated points beside the lack of fit. Throws
/// stats::InputError (too few heaps, no error degrees of freedom) with the reason.
CalibrationAnalysis analyse_design(const JobRequest& request, const std::vector<RunRow>& design_runs,
                                   const std::string& engine_version);

/// The verification runs at `parameters`: `repeats` seeds different from every design run's.
std::vector<RunPlan> verification_runs(const JobRequest& request, const nlohmann::json& parameters);

/// The verification report: each angle, mean and sd, the t test against the lab (Welch against the lab
/// angles when raw lab data were given, else one-sample against the target mean; its name is stated), the
/// interval of the difference and TOST within the margin. Throws stats::InputError with fewer than 2 heaps.
nlohmann::json verification_report(const JobRequest& request, const std::vector<RunRow>& runs);

/// The API's JSON for a surface row (GET /jobs/{id}/surface).
nlohmann::json surface_json(const SurfaceRow& surface);

}  // namespace ballast::jobs

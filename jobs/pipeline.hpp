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
#include "loop/candidates.hpp"
#include "stats/selection.hpp"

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

/// A surface that lacks fit against pure error (p < 0.05) selected again from candidates of a higher degree
/// than `degree` (1 linear, 2 quadratic, 3 cubic), with `options`: the check as the surface's
/// `selection.lack_of_fit_check` reports it (p, whether it was triggered and why, and the widened model's
/// added terms with their aliases, its lack of fit and the error before and after). `ballast fit --select`
/// reports the same as FIT.json's `lack_of_fit_check`.
nlohmann::json lack_of_fit_check(const stats::ResponseData& data, const stats::ResponseSurfaceFit& fit, int degree,
                                 const stats::SelectionOptions& options);

/// The verification runs at `parameters`: `repeats` seeds different from every design run's.
std::vector<RunPlan> verification_runs(const JobRequest& request, const nlohmann::json& parameters);

/// A calibration's last stage when its request asks for it: one lateral resistance test at `parameters`
/// (the optimum), with its lateral config's seed.
std::vector<RunPlan> lateral_stage_runs(const JobRequest& request, const nlohmann::json& parameters);

/// The verification report: each angle, mean and sd, the t test against the lab (Welch against the lab
/// angles when raw lab data were given, else one-sample against the target mean; its name is stated), the
/// interval of the difference and TOST within the margin. Throws stats::InputError with fewer than 2 heaps.
nlohmann::json verification_report(const JobRequest& request, const std::vector<RunRow>& runs);

/// A loop job's first stage: each condition of its data set under the model, with each seed.
std::vector<RunPlan> loop_prediction_runs(const JobRequest& request);
/// A loop job's runs at most: the predictions, every candidate's sensitivities and the effect added.
std::int64_t loop_planned_run_count(const JobRequest& request);

/// A loop request naming a calibration job ("calibration_job": ID) with that calibration's model put in:
/// its optimum's parameters, its repose config, and each of its factors free to move within its limits
/// (a bias the calibration absorbed is then not named as a missing effect); "calibration" records where
/// the model came from. With the calibration's fitted `surface`, "free_surface" gives its gradient at the
/// optimum by each factor, and the factors move only along its solution set (loop::Knob::surface_gradient).
/// Throws RequestError at /calibration_job for a job that is missing, of another kind, or not succeeded.
JobRequest with_calibration_model(const JobRequest& loop_request, const std::optional<JobRow>& calibration,
                                  const std::optional<SurfaceRow>& surface = std::nullopt);

/// A loop request's model (its repose config with its parameters, without a seed) and its free parameters
/// as knobs, each with the calibration surface's gradient when the request carries one (free_surface).
/// `ballast loop --calibration` resolves an exported calibration to the same.
struct LoopModel {
  nlohmann::json model;
  std::vector<loop::Knob> free;
};
LoopModel loop_model(const JobRequest& request);

/// Every config a loop's sensitivities will run, built at submission (STL names in request.stl_dir), so that
/// a knob the engine refuses is a 400 at /knobs now rather than a job that fails after its predictions.
/// Throws RequestError.
void check_loop_knobs(const JobRequest& request);

/// What a loop stage's end leads to: the next stage's runs, or the job's report.
struct LoopStep {
  std::string next_stage;           ///< "" when the job is done
  std::vector<RunPlan> runs;        ///< the next stage's
  nlohmann::json report;            ///< the job's result when done: what `ballast loop --json` writes
};
/// The step after a loop job's current stage, from every run the job has made (with each one's stored
/// result: `results[k]` is `runs[k]`'s JSON text). Throws stats::InputError when the residual analysis
/// cannot be made (too few heaps).
LoopStep advance_loop(const JobRequest& request, const std::string& stage, const std::vector<RunRow>& runs,
                      const std::vector<std::string>& results);

/// The API's JSON for a surface row (GET /jobs/{id}/surface).
nlohmann::json surface_json(const SurfaceRow& surface);

}  // namespace ballast::jobs

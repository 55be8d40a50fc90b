#pragma once
/// One lateral resistance run of a job (the sleeper pushed through its bed), and the dispatch of a run's input
/// to the test it describes.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "jobs/repose_runner.hpp"

namespace ballast::jobs {

/// Runs the lateral test of `config` (a lateral CONFIG.json object, its STL names relative to DATA/stl/) and
/// writes DATA/runs/RUN_ID/ (config.json, result.json, curve.csv, snapshots/); the outcome's result is
/// result.json with "result_folder". Progress: the preparation counts as the first 30% (by its phases), the
/// push as the rest (by the displacement). Failures are outcomes, as for run_repose. `measured`, unless null,
/// is a measured data set of lateral rounds set beside the curve (result.json's `measured`).
RunOutcome run_lateral(const nlohmann::json& config, const nlohmann::json& measured,
                       const std::filesystem::path& data_dir, std::int64_t run_id,
                       const std::atomic<bool>* stop, const std::function<void(const RunProgress&)>& progress,
                       const ReposeRunSettings& settings = {});

/// A lateral job's result from its run: the resistance readings, the plateau, the share of base, cribs and
/// shoulder, the acceptance check and the bed's density, with the run's id and folder (the curve stays in the
/// run's result, GET /runs/{id}).
nlohmann::json lateral_job_result(const RunRow& run, const std::string& run_result);

/// A run's input as stored: a repose config, or {"lateral": CONFIG} (with "measured": ROUNDS when the job
/// has them) for a lateral run; runs the right test. Whatever stops the run but a cancel (engine::RunCancelled,
/// rethrown) becomes a failed outcome with the reason: a result folder that cannot be made or written
/// (RunFolderError), or an unexpected error.
RunOutcome run_test(const nlohmann::json& input, const std::filesystem::path& data_dir, std::int64_t run_id,
                    const std::atomic<bool>* stop, const std::function<void(const RunProgress&)>& progress,
                    const ReposeRunSettings& settings = {});

}  // namespace ballast::jobs

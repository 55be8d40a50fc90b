#pragma once
/// The files through which a run made in another process (a Slurm task, `ballast task`) and the service
/// that follows it talk, all in the run's folder DATA/runs/ID/ on the file system they share: the run's
/// input (input.json, written by the service), its progress (progress.json, rewritten by the task every few
/// seconds) and its outcome (outcome.json, written once at the end). Each is written to a temporary name and
/// renamed, so a reader finds a whole file or none.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "jobs/repose_runner.hpp"
#include "jobs/store.hpp"

namespace ballast::jobs {

/// DATA/runs/ID/input.json: the repose config the run is made with (the store's `input`).
std::filesystem::path run_input_file(const std::filesystem::path& data_dir, std::int64_t run_id);
/// DATA/runs/ID/progress.json.
std::filesystem::path run_progress_file(const std::filesystem::path& data_dir, std::int64_t run_id);
/// DATA/runs/ID/outcome.json.
std::filesystem::path run_outcome_file(const std::filesystem::path& data_dir, std::int64_t run_id);

/// What a task reports of a run under way: the engine's progress and where it runs.
struct TaskProgress {
  RunProgress progress;
  std::string host;        ///< the compute node
  std::string updated_at;  ///< ISO 8601 UTC
};

/// A run's outcome as JSON, with the engine version that made it; doubles keep every bit (shortest
/// round-trip form).
nlohmann::json outcome_json(const RunOutcome& outcome, const std::string& engine_version);
/// The outcome of outcome_json's form, and the engine version. Throws std::invalid_argument naming the
/// field and the reason.
std::pair<RunOutcome, std::string> parse_outcome_json(const nlohmann::json& json);

/// Writes `value` as `path` through a temporary file in the same folder. Throws std::runtime_error.
void write_json_file_atomically(const std::filesystem::path& path, const nlohmann::json& value);

/// Writes the run's outcome file.
void write_run_outcome(const std::filesystem::path& data_dir, std::int64_t run_id, const RunOutcome& outcome,
                       const std::string& engine_version);
/// The run's outcome file, nullopt when there is none yet. A file that is there but not an outcome is an
/// std::invalid_argument naming the file, the field and the reason; one that cannot be read (a stale
/// handle, a lost mount) is an std::runtime_error, for the caller to try again.
std::optional<std::pair<RunOutcome, std::string>> read_run_outcome(const std::filesystem::path& data_dir,
                                                                   std::int64_t run_id);
/// Writes the run's progress file.
void write_run_progress(const std::filesystem::path& data_dir, std::int64_t run_id, const TaskProgress& progress);
/// The run's progress file, nullopt when it is missing or unreadable (progress is advisory).
std::optional<TaskProgress> read_run_progress(const std::filesystem::path& data_dir, std::int64_t run_id);

}  // namespace ballast::jobs

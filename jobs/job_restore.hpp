#pragma once
/// A job moved to another machine: read the folder that scripts/export-job wrote (job.json, runs.json,
/// surface.json, checkpoints/) and put the job back into a database, with its ids, its finished runs as they
/// were and its unfinished runs queued, so that `ballast serve` goes on where the other machine stopped.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "jobs/store.hpp"

namespace ballast::jobs {

/// An export folder that cannot be restored; what() names the file, the field and the reason.
class RestoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What restore_job put back.
struct RestoreSummary {
  std::int64_t job_id = 0;
  std::string job_state, engine_version;
  std::int64_t runs_finished = 0, runs_queued = 0, checkpoints = 0;
  bool surface = false;
};

/// Reads an export folder into rows; throws RestoreError.
RestoredJob read_export(const std::filesystem::path& export_dir);

/// Restores the exported job into the store, and each unfinished run's checkpoint
/// (EXPORT/checkpoints/run-ID.bin.gz, gzip) into DATA/runs/ID/checkpoint.bin. The checkpoint carries its
/// engine version and config hash, so a run resumes from it only where it was made for that run.
RestoreSummary restore_job(Store& store, const std::filesystem::path& export_dir,
                           const std::filesystem::path& data_dir);

/// Writes a gzip file's contents to `to` (through a temporary name); throws RestoreError.
void gunzip_file(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace ballast::jobs

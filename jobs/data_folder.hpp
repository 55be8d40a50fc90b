#pragma once
/// The layout of the service's data folder, and the rule for file names in requests. DATA/runs/ID/ holds
/// run ID's result folder; DATA/stl/ holds the STL stones requests may name. A request names a file by its
/// path relative to DATA/stl/: absolute paths, '..' and symbolic links that lead out of the folder are
/// refused, so a request can read nothing else on the machine. Everything the store keeps is relative to
/// the data folder, so a database and its data folder can be moved together.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace ballast::jobs {

/// DATA/stl: the folder requests name their STL files in.
std::filesystem::path stl_folder(const std::filesystem::path& data_dir);

/// A run's result folder relative to the data folder: "runs/ID" (what the run's result stores).
std::string run_folder_name(std::int64_t run_id);

/// A run's result folder: DATA/runs/ID.
std::filesystem::path run_folder(const std::filesystem::path& data_dir, std::int64_t run_id);

/// A result folder that cannot be made or written (a full or read-only disk, a file in its place): the run
/// fails with this reason, which names the folder.
class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Makes DATA/runs/ID (and the folders above it) when it is not there; throws RunFolderError.
void make_run_folder(const std::filesystem::path& run_dir);

/// Runs `write` (which writes the run's files into `run_dir`, made first), turning its failure into a
/// RunFolderError that names the folder.
void write_into_run_folder(const std::filesystem::path& run_dir, const std::function<void()>& write);

/// Checks the form of every file name a repose config gives (a relative path without '..'), which needs no
/// folder. Throws RequestError with `prefix` + the name's pointer into the config ("/repose/shape/stl").
void check_file_names(const nlohmann::json& repose_config, const std::string& prefix);

/// Checks that every file name of the config is well formed and is, after symbolic links are followed, a
/// regular file inside `folder`. Throws RequestError as check_file_names does.
void check_files_in(const nlohmann::json& repose_config, const std::filesystem::path& folder,
                    const std::string& prefix);

}  // namespace ballast::jobs

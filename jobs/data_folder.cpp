#include "jobs/data_folder.hpp"

#include <algorithm>
#include <system_error>

#include "jobs/errors.hpp"
#include "scene/repose_config.hpp"

namespace ballast::jobs {

namespace fs = std::filesystem;

namespace {
// How errors name the folder: the client knows the server's --data option, not its absolute path, and
// need not learn it.
constexpr const char* kFolder = "the server's STL folder (DATA/stl/, DATA the server's --data folder)";

std::string quoted(const std::string& name) { return "'" + name + "'"; }
}  // namespace

fs::path stl_folder(const fs::path& data_dir) { return data_dir / "stl"; }

std::string run_folder_name(std::int64_t run_id) { return "runs/" + std::to_string(run_id); }

fs::path run_folder(const fs::path& data_dir, std::int64_t run_id) {
  return data_dir / "runs" / std::to_string(run_id);
}

namespace {
// DATA/runs/ID, as the operator who gave --data reads it.
std::string folder_label(const fs::path& run_dir) {
  return "the result folder DATA/runs/" + run_dir.filename().string();
}
}  // namespace

void make_run_folder(const fs::path& run_dir) {
  std::error_code error;
  fs::create_directories(run_dir, error);
  if (error) throw RunFolderError(folder_label(run_dir) + " cannot be made: " + error.message());
  if (!fs::is_directory(run_dir, error))
    throw RunFolderError(folder_label(run_dir) + " cannot be made: something else has its name");
}

void write_into_run_folder(const fs::path& run_dir, const std::function<void()>& write) {
  make_run_folder(run_dir);
  try {
    write();
  } catch (const std::exception& failure) {
    throw RunFolderError(folder_label(run_dir) + " cannot take the run's files: " + failure.what());
  }
}

void check_file_names(const nlohmann::json& config, const std::string& prefix) {
  for (const scene::NamedFile& file : scene::repose_config_files(config)) {
    const std::string pointer = prefix + file.pointer;
    if (file.name.empty()) throw RequestError(pointer, std::string("must name a file in ") + kFolder);
    if (file.name.find('\0') != std::string::npos)
      throw RequestError(pointer, "must not contain a NUL character");
    const fs::path path(file.name);
    if (path.is_absolute()) {
      throw RequestError(pointer,
                         quoted(file.name) + " is an absolute path: name the file relative to " + kFolder);
    }
    if (std::any_of(path.begin(), path.end(), [](const fs::path& part) { return part == ".."; })) {
      throw RequestError(pointer,
                         quoted(file.name) + " contains '..': name the file inside " + std::string(kFolder));
    }
  }
}

void check_files_in(const nlohmann::json& config, const fs::path& folder, const std::string& prefix) {
  check_file_names(config, prefix);
  const auto files = scene::repose_config_files(config);
  if (files.empty()) return;
  std::error_code error;
  const fs::path root = fs::canonical(folder, error);
  if (error) {
    throw RequestError(prefix + files.front().pointer, "no file " + quoted(files.front().name) + " in " +
                                                           kFolder + ": the folder does not exist");
  }
  for (const scene::NamedFile& file : files) {
    const std::string pointer = prefix + file.pointer;
    const fs::path real = fs::canonical(root / file.name, error);
    if (error) {
      throw RequestError(pointer, error == std::errc::no_such_file_or_directory
                                      ? "no file " + quoted(file.name) + " in " + kFolder
                                      : quoted(file.name) + " cannot be read: " + error.message());
    }
    // canonical() has followed every symbolic link: what is left must still start with the folder.
    if (std::mismatch(root.begin(), root.end(), real.begin(), real.end()).first != root.end()) {
      throw RequestError(pointer, quoted(file.name) + " leads out of " + std::string(kFolder) +
                                      " through a symbolic link: only files inside it may be named");
    }
    if (!fs::is_regular_file(real, error)) {
      throw RequestError(pointer,
                         quoted(file.name) + " in " + std::string(kFolder) + " is not a regular file");
    }
  }
}

}  // namespace ballast::jobs

#include "engine/checkpoint_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"

namespace ballast::engine {

CheckpointFile::CheckpointFile(std::string path, double interval_seconds, std::string magic, std::uint32_t format,
                               std::string key)
    : path_(std::move(path)),
      interval_(interval_seconds),
      magic_(std::move(magic)),
      format_(format),
      key_(std::move(key)),
      last_(std::chrono::steady_clock::now()) {}

bool CheckpointFile::due() {
  if (!enabled()) return false;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_) return false;
  last_ = now;
  return true;
}

void CheckpointFile::write(double wall_time, const std::function<void(StateWriter&, std::ostream&)>& body,
                           std::vector<std::string>& warnings) {
  const std::filesystem::path file(path_);
  const std::filesystem::path part = file.string() + ".part";
  std::error_code error;
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    StateWriter io(out);
    io(magic_), io(format_), io(std::string(engine_version())), io(key_), io(wall_time);
    try {
      if (out) body(io, out);
    } catch (const SimulationError&) {
      out.setstate(std::ios::badbit);
    }
    out.flush();
    if (!out) error = std::make_error_code(std::errc::io_error);
  }
  // A reader sees the old checkpoint or the new one, never half of one.
  if (!error) std::filesystem::rename(part, file, error);
  if (!error) return;
  std::filesystem::remove(part, error);
  if (!warned_) {
    warnings.push_back("checkpoint: cannot write " + part.string() + " (is the disk full?); the run went on");
    warned_ = true;
  }
}

bool CheckpointFile::read(double& earlier_wall_time,
                          const std::function<void(StateReader&, std::istream&, std::uint64_t)>& body) {
  if (!enabled() || !std::filesystem::exists(path_)) return false;
  std::error_code error;
  const std::uint64_t bytes = std::filesystem::file_size(path_, error);
  if (error) throw SceneError("checkpoint: cannot read its size");
  std::ifstream in(path_, std::ios::binary);
  StateReader io(in, bytes);
  std::string magic;
  io(magic);
  if (magic != magic_) throw SceneError("checkpoint: not a checkpoint of this test");
  io.expect(format_, "the checkpoint's format");
  io.expect(std::string(engine_version()), "the engine version");
  io.expect(key_, "the config");
  io(earlier_wall_time);
  body(io, in, bytes);
  return true;
}

std::string CheckpointFile::set_aside(const std::string& reason) {
  std::error_code ignored;
  std::filesystem::rename(path_, path_ + ".refused", ignored);
  return reason + ": " + path_ + " was not resumed; the run started again";
}

void CheckpointFile::remove() {
  if (!enabled()) return;
  std::error_code ignored;
  std::filesystem::remove(path_, ignored);
}

}  // namespace ballast::engine

#pragma once
/// Repose and lateral runs made in this process, several at once (one engine thread each), for commands
/// that need a batch of heaps or pushes without the service: `ballast loop` and `ballast synth`.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ballast::cli {

/// What one run measured, or why it has no heap.
struct LocalHeap {
  bool heap = false;
  double height_m = 0.0;
  std::vector<double> radii_m;
  std::string reason;  ///< no heap: the measurement's reason or the error that stopped the run
  double wall_time = 0.0;
};

/// Runs each repose config (STL paths relative to `base_dir`) on `jobs` threads; progress lines on stderr.
/// A config the schema refuses throws SceneInputError naming the run; a run that stops on a guard is a
/// LocalHeap without a heap.
std::vector<LocalHeap> run_repose_configs(const std::vector<nlohmann::json>& configs,
                                          const std::string& base_dir, int jobs);

/// What one lateral run measured: its curve (the pushed sleeper's displacement, m, and the bed's lateral
/// resistance, N), or why it has none.
struct LocalPush {
  bool pushed = false;
  std::vector<double> displacement_m, force_n;
  std::string reason;  ///< not pushed: the error that stopped the run
  double wall_time = 0.0;
};

/// Runs each lateral config (STL paths relative to `base_dir`) on `jobs` threads, as run_repose_configs.
std::vector<LocalPush> run_lateral_configs(const std::vector<nlohmann::json>& configs, const std::string& base_dir,
                                           int jobs);

/// Runs at once by default: the machine's cores.
int default_jobs();

/// Writes `doc` to `path` whole or not at all (through PATH.part).
void write_json(const std::string& path, const nlohmann::json& doc);

/// A JSON argument given inline ("{...}") or as a file name; `what` names it in errors.
nlohmann::json json_argument(const std::string& text, const std::string& what);

}  // namespace ballast::cli

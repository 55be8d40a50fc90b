#pragma once
// The options `ballast repose` and `ballast lateral` share: one config file, a result folder and its
// checkpoint.
#include <optional>
#include <string>
#include <vector>

namespace ballast::cli {

struct TestRunOptions {
  std::string config_path;
  std::string out_dir = "result";
  std::optional<double> checkpoint_interval;  ///< s of wall time; unset: the test's default
  bool checkpoints = true;
  std::optional<std::string> measured_path;  ///< lateral only: measured rounds to set beside the curve
};

/// Parses CONFIG.json [--out DIR] [--checkpoint-interval S | --no-checkpoint] (and for `lateral`,
/// [--measured FILE]) for `command`; throws UsageError naming the option.
TestRunOptions parse_test_run_options(const std::vector<std::string>& args, const std::string& command);

/// Where DIR's checkpoint lives (DIR/checkpoint.bin), creating DIR; says so on stderr when it will resume.
std::string prepare_checkpoint(const TestRunOptions& options);

}  // namespace ballast::cli

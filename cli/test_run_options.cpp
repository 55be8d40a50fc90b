#include "cli/test_run_options.hpp"

#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"

namespace ballast::cli {

TestRunOptions parse_test_run_options(const std::vector<std::string>& args, const std::string& command) {
  TestRunOptions o;
  std::optional<std::string> config_path;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out") {
      if (i + 1 == args.size()) throw UsageError("--out needs a folder");
      o.out_dir = args[++i];
    } else if (args[i] == "--checkpoint-interval") {
      if (i + 1 == args.size()) throw UsageError("--checkpoint-interval needs a number of seconds");
      o.checkpoint_interval = parse_number("--checkpoint-interval", args[++i]);
      if (*o.checkpoint_interval < 0.0) throw UsageError("--checkpoint-interval: must be >= 0 s");
    } else if (args[i] == "--no-checkpoint") {
      o.checkpoints = false;
    } else if (args[i] == "--measured" && command == "lateral") {
      if (i + 1 == args.size()) throw UsageError("--measured needs a measured data file");
      o.measured_path = args[++i];
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw UsageError("unknown option '" + args[i] + "' for " + command);
    } else if (config_path) {
      throw UsageError(command + " takes one config file");
    } else {
      config_path = args[i];
    }
  }
  if (!config_path) throw UsageError(command + " needs a config file (an empty object {} runs the defaults)");
  if (o.out_dir.empty()) throw UsageError("--out needs a folder");
  o.config_path = *config_path;
  return o;
}

std::string prepare_checkpoint(const TestRunOptions& options) {
  std::filesystem::create_directories(options.out_dir);
  const std::string file = (std::filesystem::path(options.out_dir) / "checkpoint.bin").string();
  if (std::filesystem::exists(file)) std::cerr << "resuming from " << file << "\n";
  return file;
}

}  // namespace ballast::cli

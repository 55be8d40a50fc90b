// `ballast`: a table of subcommands, and the one place that turns exceptions into messages and exit codes.
#include <cmath>
#include <exception>
#include <fstream>
#include <iostream>
#include <ostream>
#include <string_view>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/service_commands.hpp"
#include "cli/stats_commands.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "scene/scene_loader.hpp"

namespace ballast::cli {

scene::SceneFile load_scene(const std::string& path) {
  try {
    return scene::read_scene_file(path);
  } catch (const scene::SceneFileError& error) {
    throw SceneInputError("scene " + path + ": " + error.what());
  }
}

int parse_whole(const std::string& name, const std::string& text, int low, int high) {
  std::size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value < low || value > high)
    throw UsageError(name + ": '" + text + "' must be a whole number from " + std::to_string(low) + " to " +
                     std::to_string(high));
  return value;
}

std::string read_token_file(const std::string& path, const std::string& command) {
  std::ifstream in(path);
  if (!in) throw UsageError(command + ": --token-file: cannot read " + path);
  std::string token;
  std::getline(in, token);
  const auto first = token.find_first_not_of(" \t\r"), last = token.find_last_not_of(" \t\r");
  token = first == std::string::npos ? "" : token.substr(first, last - first + 1);
  if (token.size() < 16) {
    throw UsageError(command + ": --token-file: " + path + " must hold a token of at least 16 characters on its " +
                     "first line (for example: head -c 24 /dev/urandom | base64 > " + path + ")");
  }
  return token;
}

double parse_number(const std::string& name, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw UsageError(name + ": '" + text + "' is not a number");
  }
  return value;
}

namespace {

int version_command(const std::vector<std::string>& args) {
  if (!args.empty()) throw UsageError("version takes no arguments");
  std::cout << engine::engine_version() << "\n";
  return kExitOk;
}

int help_command(const std::vector<std::string>& args);

struct Command {
  const char* name;
  const char* arguments;
  const char* summary;
  CommandFunction function;
};

// One line per subcommand.
constexpr Command kCommands[] = {
    {"run", "SCENE.json [--out DIR]", "run a scene; write DIR/result.json and DIR/scene.json (DIR: ./result)",
     run_command},
    {"repose", "CONFIG.json [--out DIR]", "the injection angle-of-repose test; write DIR/result.json", repose_command},
    {"lateral", "CONFIG.json [--out DIR]", "the lateral resistance of a ballasted bed; write DIR/result.json",
     lateral_command},
    {"render", "STATE.json [--view V] [--size WxH] [--color F] [--ortho] [-o PNG] [--vtu VTU]",
     "a PNG picture (OSMesa) and/or ParaView .vtu of a particle state", render_command},
    {"measure-heap", "FILE [--format csv|liggghts] [--json]", "a heap from any code measured by the repose rule",
     measure_heap_command},
    {"loop", "DATA.json [--model MODEL.json | --calibration DIR] [--seeds N] [--json OUT]",
     "a model against measured data: residuals, bias, trends, scatter", loop_command},
    {"synth", "--out DATA.json [--condition J].. [--actual J] [--replicates N]",
     "a measured data set made by the engine, with undeclared effects", synth_command},
    {"shapes", "[--spheres N] [--min-radius-ratio R] [--stl FILE --scale S]", "ballast shapes filled with spheres", shapes_command},
    {"design", "bbd|ccd|factorial ...", "a designed experiment's runs (CSV or JSON)", design_command},
    {"fit", "DATA.csv --response Y ...", "response-surface fit, ANOVA, term selection (FIT.json)", fit_command},
    {"optimize", "FIT.json --target T", "settings that bring the prediction to a target (band)", optimize_command},
    {"surface", "FIT.json --x B --y C", "predictions on a grid over two factors", surface_command},
    {"desirability", "--goal FIT=GOAL", "several responses at once (Derringer-Suich)", desirability_command},
    {"ttest", "--sample X,.. --mu M", "t tests and equivalence (TOST) for verification runs", ttest_command},
    {"lab", "repose DATA.json", "laboratory angle of repose, seed paper Eqs. (2)-(7)", lab_command},
    {"serve", "[--db FILE] [--port N] [--workers N] [--threads-per-run N] [--data DIR] [--executor slurm]",
     "the job service (HTTP API under /api/v1, web page at /)", serve_command},
    {"submit", "REQUEST.json [--wait] [--server URL]", "submit a job to the service; --wait follows it", submit_command},
    {"status", "ID [--server URL]", "print a job of the service", status_command},
    {"restore", "EXPORT_DIR [--db FILE] [--data DIR]", "a job exported from another machine, to serve again",
     restore_command},
    {"task", "--data DIR --runs-file FILE [--index N]", "one Slurm array task of serve --executor slurm",
     task_command},
    {"version", "", "print the engine version", version_command},
    {"help", "", "print this help", help_command},
};

void print_usage(std::ostream& out = std::cerr) {
  out << "usage: ballast <command> [arguments]   (ballast COMMAND --help for its options)\n\ncommands:\n";
  for (const Command& command : kCommands) {
    const std::string synopsis = std::string(command.name) + " " + command.arguments;
    out << "  " << synopsis << std::string(synopsis.size() < 32 ? 32 - synopsis.size() : 1, ' ')
        << command.summary << "\n";
  }
}

// A command's help: its own text, or its line of the table.
int print_command_help(const Command& command) {
  const std::string_view text = command_help(command.name);
  if (text.empty()) {
    std::cout << "usage: ballast " << command.name << " " << command.arguments << "\n\n" << command.summary << "\n";
  } else {
    std::cout << text;
  }
  return kExitOk;
}

const Command* find_command(const std::string& name) {
  for (const Command& command : kCommands) {
    if (name == command.name) return &command;
  }
  return nullptr;
}

// `ballast help [COMMAND]` asks for help, so it succeeds; a bare `ballast` is a usage error.
int help_command(const std::vector<std::string>& args) {
  if (args.empty()) {
    print_usage(std::cout);
    return kExitOk;
  }
  const Command* command = find_command(args[0]);
  if (!command) throw UsageError("help: unknown command '" + args[0] + "'");
  return print_command_help(*command);
}

bool asks_for_help(const std::vector<std::string>& args) {
  return !args.empty() && (args[0] == "--help" || args[0] == "-h");
}

int dispatch(int argc, char** argv) {
  if (argc < 2) {
    print_usage();
    return kExitBadInput;
  }
  const std::string name = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (name == "--help" || name == "-h") return help_command({});
  const Command* command = find_command(name);
  if (!command) {
    std::cerr << "error: unknown command '" << name << "'\n";
    print_usage();
    return kExitBadInput;
  }
  if (asks_for_help(args) && !command_help(name).empty()) return print_command_help(*command);
  return command->function(args);
}

}  // namespace
}  // namespace ballast::cli

int main(int argc, char** argv) {
  namespace cli = ballast::cli;
  namespace engine = ballast::engine;
  try {
    return cli::dispatch(argc, argv);
  } catch (const cli::UsageError& error) {
    std::cerr << "error: " << error.what() << "\n";
    cli::print_usage();
    return cli::kExitBadInput;
  } catch (const cli::SceneInputError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return cli::kExitBadInput;
  } catch (const engine::SceneError& error) {
    std::cerr << "error: scene: " << error.what() << "\n";
    return cli::kExitBadInput;
  } catch (const engine::SimulationError& error) {
    std::cerr << "error: simulation stopped: " << error.what() << "\n";
    return cli::kExitSimulation;
  } catch (const std::exception& error) {
    std::cerr << "error: " << error.what() << "\n";
    return cli::kExitFailure;
  }
}

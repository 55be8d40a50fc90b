#pragma once
/// The subcommands of `ballast` and what they share: argument errors, scene loading and exit codes.
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene_loader.hpp"

namespace ballast::cli {

/// Process exit codes.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     ///< anything else, such as a result folder that cannot be written
inline constexpr int kExitBadInput = 2;    ///< bad command line or bad scene
inline constexpr int kExitSimulation = 3;  ///< the simulation stopped on a guard

/// A bad command line; the message says what is wrong and the usage is printed after it.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A scene file that was refused, with its path in the message: "scene PATH: /pointer: reason".
class SceneInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// scene::read_scene_file, with the path put into the error message. Throws SceneInputError.
scene::SceneFile load_scene(const std::string& path);

/// The whole of `text` as a finite number, or a UsageError "NAME: 'TEXT' is not a number".
double parse_number(const std::string& name, const std::string& text);
/// The whole of `text` as a whole number in [low, high], or a UsageError naming NAME and the range.
int parse_whole(const std::string& name, const std::string& text, int low, int high);
/// A service token: the file's first line without surrounding white space, at least 16 characters (so that
/// it is not a word one could guess); a UsageError for `command` otherwise.
std::string read_token_file(const std::string& path, const std::string& command);

/// What `ballast COMMAND --help` prints (usage, options, defaults; cli/help_texts.cpp), or empty for a
/// command that answers --help itself.
std::string_view command_help(std::string_view command);

/// A subcommand: called with the arguments after its name, returns the exit code, reports errors by throwing.
using CommandFunction = int (*)(const std::vector<std::string>& args);

/// `ballast run SCENE.json [--out DIR]`.
int run_command(const std::vector<std::string>& args);
int shapes_command(const std::vector<std::string>& args);  ///< `ballast shapes`: the shape table.
/// `ballast repose CONFIG.json [--out DIR]`: the injection repose test.
int repose_command(const std::vector<std::string>& args);
int render_command(const std::vector<std::string>& args);  ///< `ballast render STATE.json`: PNG and .vtu.
/// `ballast lateral CONFIG.json [--out DIR]`: the lateral resistance test of a ballasted bed.
int lateral_command(const std::vector<std::string>& args);

/// `ballast measure-heap FILE`: a LIGGGHTS dump or x,y,z,r CSV measured by the repose test's heap rule.
int measure_heap_command(const std::vector<std::string>& args);

/// `ballast loop DATA.json --model MODEL.json`: residuals of a model against a measured data set.
int loop_command(const std::vector<std::string>& args);
/// `ballast synth --out DATA.json ...`: a measured data set made by the engine.
int synth_command(const std::vector<std::string>& args);

}  // namespace ballast::cli

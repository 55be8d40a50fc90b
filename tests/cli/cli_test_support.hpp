#pragma once
// What the end-to-end tests share: a temporary folder, file reading, and running the real `ballast`.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ballast::test {

namespace fs = std::filesystem;
using nlohmann::json;

inline const std::string kData = BALLAST_TEST_DATA;

/// A fresh folder under the system temp folder, removed again at the end of the test; `name` keeps test
/// programs that run at once (ctest -j) apart.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name = "cli")
      : path(fs::temp_directory_path() / ("ballast-" + name + "-test-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// `text` as one shell word.
inline std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  quoted += '\'';
  return quoted;
}

/// What a run of `ballast` left: its exit code and what it printed.
struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

/// Runs `ballast ARGS...` through the shell with stdout and stderr captured in files of `temp`.
inline Outcome run_ballast(const TempDir& temp, const std::vector<std::string>& args) {
  const fs::path out = temp.path / "stdout.txt", err = temp.path / "stderr.txt";
  std::string command = shell_quote(BALLAST_EXE);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "literal" + std::string temporaries.
  for (const std::string& arg : args) command.append(" ").append(shell_quote(arg));
  command.append(" >").append(shell_quote(out.string())).append(" 2>").append(shell_quote(err.string()));
  const int status = std::system(command.c_str());
  Outcome outcome;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  outcome.out = read_text(out);
  outcome.err = read_text(err);
  return outcome;
}


}  // namespace ballast::test

#pragma once
// What the job-service tests share: a fresh database file per test, the fast-mode requests, and polling.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace ballast::test {

namespace fs = std::filesystem;

/// A fresh folder for one test's database and result folders, removed at the end.
struct ServiceDir {
  fs::path path;
  explicit ServiceDir(const std::string& name)
      : path(fs::temp_directory_path() / ("ballast-jobs-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ServiceDir() { fs::remove_all(path); }
  std::string db() const { return (path / "jobs.db").string(); }
  std::string data() const { return (path / "data").string(); }
};

/// A JSON file of tests/data/jobs.
inline nlohmann::json job_data(const std::string& name) {
  std::ifstream in(std::string(BALLAST_TEST_DATA) + "/jobs/" + name);
  return nlohmann::json::parse(in);
}

/// Polls `done` every 50 ms for at most `seconds`; returns whether it became true.
inline bool wait_for(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

}  // namespace ballast::test

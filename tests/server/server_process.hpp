#pragma once
// The real `ballast serve` as a child process on a free loopback port, for end-to-end tests.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ballast::test {

/// `ballast serve --port 0` on a database; the port is read from its "listening on" line.
class ServerProcess {
 public:
  /// Starts the server (with `extra` options after the usual ones) and waits (up to 20 s) until it listens.
  ServerProcess(const std::string& db, const std::string& data, const std::string& log, int workers = 2,
                const std::vector<std::string>& extra = {})
      : log_(log) {
    std::filesystem::remove(log);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      if (!std::freopen(log.c_str(), "w", stderr)) ::_exit(127);
      const std::string w = std::to_string(workers);
      std::vector<const char*> argv = {BALLAST_EXE, "serve", "--db", db.c_str(), "--data", data.c_str(),
                                       "--port", "0", "--workers", w.c_str()};
      for (const std::string& e : extra) argv.push_back(e.c_str());
      argv.push_back(nullptr);
      ::execv(BALLAST_EXE, const_cast<char* const*>(argv.data()));
      ::_exit(127);
    }
    const std::regex listening("listening on http://127\\.0\\.0\\.1:([0-9]+)");
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < end) {
      std::smatch m;
      const std::string text = log_text();
      if (std::regex_search(text, m, listening)) {
        port_ = std::stoi(m[1].str());
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    stop(SIGKILL);
    throw std::runtime_error("ballast serve did not start: " + log_text());
  }
  ~ServerProcess() { stop(SIGKILL); }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  /// Its process id.
  pid_t pid() const { return pid_; }
  /// The port it listens on.
  int port() const { return port_; }
  /// "http://127.0.0.1:PORT".
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  /// Whether the process is still alive.
  bool alive() const { return pid_ > 0 && ::kill(pid_, 0) == 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }
  /// Sends `signal` and reaps the process; returns its wait status (-1 if already gone).
  int stop(int signal) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  /// What it wrote to stderr.
  std::string log_text() const {
    std::ifstream in(log_);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

 private:
  std::string log_;
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace ballast::test

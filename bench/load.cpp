// ballast_bench_load: how quickly `ballast serve` answers while its workers run DEM, against idle. Starts the
// real server (a fresh database in a temporary folder) three times: without workers (idle), then with two
// workers busy on a tiny calibration with the DEM threads at nice 0 and at the default nice 10, and times
// GET /api/v1/jobs/{id} and POST /api/v1/jobs of a small job in each. Prints requests per second, p50 and
// p99 latency, and the ratios busy / idle (this machine's two cores are noisy: read the ratios).
//   ballast_bench_load [--gets N] [--posts N]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Server {
  pid_t pid = -1;
  int port = 0;
  fs::path dir;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Server start(const fs::path& dir, int workers, int nice) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  Server s;
  s.dir = dir;
  const std::string log = (dir / "serve.log").string(), db = (dir / "ballast.db").string(),
                    data = (dir / "data").string(), w = std::to_string(workers), n = std::to_string(nice);
  s.pid = ::fork();
  if (s.pid == 0) {
    if (!std::freopen(log.c_str(), "w", stderr)) ::_exit(127);
    ::execl(BALLAST_EXE, BALLAST_EXE, "serve", "--db", db.c_str(), "--data", data.c_str(), "--port", "0",
            "--workers", w.c_str(), "--worker-nice", n.c_str(), "--max-queued-jobs", "100000", "--web", "",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const std::regex listening("listening on http://127\\.0\\.0\\.1:([0-9]+)");
  for (int k = 0; k < 400; ++k) {
    std::smatch m;
    const std::string text = read_file(log);
    if (std::regex_search(text, m, listening)) {
      s.port = std::stoi(m[1].str());
      return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("ballast serve did not start: " + read_file(log));
}

void stop(Server& s) {
  if (s.pid <= 0) return;
  ::kill(s.pid, SIGKILL);
  ::waitpid(s.pid, nullptr, 0);
  s.pid = -1;
  fs::remove_all(s.dir);
}

struct Figures {
  double per_second = 0.0, p50_ms = 0.0, p99_ms = 0.0;
};

template <class Request>
Figures time_requests(int count, Request request) {
  std::vector<double> ms;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < count; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    request();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::sort(ms.begin(), ms.end());
  return {count / total, ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 99 / 100)]};
}

std::string small_job() {
  return json{{"kind", "repose"},
              {"repose", json::parse(read_file(fs::path(BALLAST_SOURCE_DIR) / "tests/data/jobs/tiny_repose.json"))}}
      .dump();
}

// One server: the GETs and POSTs timed, while `busy` (a calibration) keeps its workers running DEM.
std::pair<Figures, Figures> measure(const fs::path& dir, int workers, int nice, int gets, int posts) {
  Server s = start(dir, workers, nice);
  httplib::Client c("127.0.0.1", s.port);
  const std::string job = small_job();
  if (workers > 0) {
    const std::string calibration = read_file(fs::path(BALLAST_SOURCE_DIR) / "tests/data/jobs/tiny_calibration.json");
    c.Post("/api/v1/jobs", calibration, "application/json");
    // Until both workers have a run.
    for (int k = 0; k < 200; ++k) {
      const auto r = c.Get("/api/v1/jobs/1");
      if (r && r->status == 200 && json::parse(r->body).at("progress").at("running").size() >= 2) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  } else {
    c.Post("/api/v1/jobs", job, "application/json");
  }
  const Figures get = time_requests(gets, [&] {
    const auto r = c.Get("/api/v1/jobs/1");
    if (!r || r->status != 200) throw std::runtime_error("GET /api/v1/jobs/1 failed");
  });
  const Figures post = time_requests(posts, [&] {
    const auto r = c.Post("/api/v1/jobs", job, "application/json");
    if (!r || r->status != 201) throw std::runtime_error("POST /api/v1/jobs failed");
  });
  stop(s);
  return {get, post};
}

void print(const char* name, const Figures& f) {
  std::printf("  %-34s %8.0f req/s   p50 %7.2f ms   p99 %7.2f ms\n", name, f.per_second, f.p50_ms, f.p99_ms);
}

}  // namespace

int main(int argc, char** argv) {
  int gets = 2000, posts = 200;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--gets" || a == "--posts") && i + 1 < argc) {
      (a == "--gets" ? gets : posts) = std::max(10, std::atoi(argv[++i]));
    } else {
      std::cerr << "usage: ballast_bench_load [--gets N] [--posts N]\n"
                   "  the server idle, then its two workers on DEM at nice 0 and at nice 10: GET /jobs/{id} and\n"
                   "  POST /jobs timed in each; p50, p99 and the busy / idle ratios\n";
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  const fs::path base = fs::temp_directory_path() / ("ballast-bench-load-" + std::to_string(::getpid()));
  const auto idle = measure(base / "idle", 0, 10, gets, posts);
  const auto busy0 = measure(base / "busy-nice0", 2, 0, gets, posts);
  const auto busy10 = measure(base / "busy-nice10", 2, 10, gets, posts);
  std::printf("ballast serve, %d GETs of /api/v1/jobs/1 and %d POSTs of /api/v1/jobs, one client, sequential\n",
              gets, posts);
  print("GET  idle", idle.first);
  print("GET  2 workers on DEM at nice 0", busy0.first);
  print("GET  2 workers on DEM at nice 10", busy10.first);
  print("POST idle", idle.second);
  print("POST 2 workers on DEM at nice 0", busy0.second);
  print("POST 2 workers on DEM at nice 10", busy10.second);
  std::printf("p99 busy / idle: GET %.2f (nice 0), %.2f (nice 10); POST %.2f (nice 0), %.2f (nice 10)\n",
              busy0.first.p99_ms / idle.first.p99_ms, busy10.first.p99_ms / idle.first.p99_ms,
              busy0.second.p99_ms / idle.second.p99_ms, busy10.second.p99_ms / idle.second.p99_ms);
  fs::remove_all(base);
  return 0;
}

// A database the server cannot or must not write, through the real `ballast serve`: it serves the jobs, runs
// and heap pictures the file holds, runs nothing, and answers every write with 503 and the reason. Once with
// --read-only on an ordinary file, once on a file system mounted read-only (which needs root and a kernel
// that lets the test mount a tmpfs: elsewhere that case says so and checks nothing).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "server_process.hpp"
#include "server_test_support.hpp"

using namespace ballast;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A folder that is a small tmpfs of its own, which can be remounted read-only; unmounted at the end.
struct TmpfsMount {
  fs::path path;
  bool mounted = false;
  explicit TmpfsMount(fs::path where) : path(std::move(where)) {
    fs::create_directories(path);
    mounted = std::system(("mount -t tmpfs -o size=64m tmpfs '" + path.string() + "' 2>/dev/null").c_str()) == 0;
  }
  bool remount_read_only() const {
    return std::system(("mount -o remount,ro '" + path.string() + "'").c_str()) == 0;
  }
  ~TmpfsMount() {
    if (mounted) std::system(("umount '" + path.string() + "'").c_str());
  }
};

// A finished tiny repose job (job 1, one run with its snapshots) and a queued one (job 2), left by servers
// that have stopped, so the database is closed.
void make_jobs(const std::string& db, const std::string& data, const fs::path& log) {
  const std::string body = test::job_data("tiny_repose_job.json").dump();
  {
    test::ServerProcess server(db, data, log.string(), 1);
    httplib::Client c("127.0.0.1", server.port());
    const auto created = c.Post("/api/v1/jobs", body, "application/json");
    REQUIRE(created);
    REQUIRE(created->status == 201);
    REQUIRE(test::wait_for([&] { return json::parse(c.Get("/api/v1/jobs/1")->body).at("state") == "succeeded"; },
                           180));
    REQUIRE(server.stop(SIGTERM) == 0);
  }
  test::ServerProcess server(db, data, log.string(), 0);
  httplib::Client c("127.0.0.1", server.port());
  REQUIRE(c.Post("/api/v1/jobs", body, "application/json")->status == 201);
  REQUIRE(server.stop(SIGTERM) == 0);
}

// What a read-only server must do with the two jobs: serve them as they are, refuse writes naming `reason`.
void check_read_only_server(const test::ServerProcess& server, const std::string& reason) {
  httplib::Client c("127.0.0.1", server.port());
  const json health = json::parse(c.Get("/api/v1/health")->body);
  CHECK(health.at("read_only") == true);
  CHECK(health.at("workers") == 0);
  CHECK(json::parse(c.Get("/api/v1/jobs/1")->body).at("state") == "succeeded");
  const json runs = json::parse(c.Get("/api/v1/jobs/1/runs")->body).at("runs");
  REQUIRE(runs.size() == 1);
  const auto picture = c.Get((runs[0].at("url").get<std::string>() + "/snapshot.png?size=64x48").c_str());
  REQUIRE(picture);
  CHECK(picture->status == 200);
  CHECK(picture->get_header_value("Content-Type") == "image/png");

  const auto submitted = c.Post("/api/v1/jobs", test::job_data("tiny_repose_job.json").dump(), "application/json");
  REQUIRE(submitted);
  CHECK(submitted->status == 503);
  const std::string detail = json::parse(submitted->body).at("detail");
  CHECK_THAT(detail, Catch::Contains("read-only") && Catch::Contains(reason));
  const auto cancelled = c.Post("/api/v1/jobs/2/cancel", "", "application/json");
  REQUIRE(cancelled);
  CHECK(cancelled->status == 503);
  CHECK_THAT(cancelled->body, Catch::Contains("read-only"));
  // No worker takes the queued job: it is as the file holds it.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  CHECK(json::parse(c.Get("/api/v1/jobs/2")->body).at("state") == "queued");
  CHECK(json::parse(c.Get("/api/v1/jobs?limit=10")->body).at("total") == 2);
  CHECK_THAT(server.log_text(), Catch::Contains("serving reads only"));
}

}  // namespace

TEST_CASE("serve --read-only serves a database's jobs and pictures, runs nothing and refuses writes with 503",
          "[e2e][http][read-only]") {
  test::ServiceDir dir("read-only-flag");
  make_jobs(dir.db(), dir.data(), dir.path / "make.log");
  const std::string before = file_bytes(dir.db());
  {
    test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 2, {"--read-only"});
    check_read_only_server(server, "on request");
    REQUIRE(server.stop(SIGTERM) == 0);
  }
  CHECK(file_bytes(dir.db()) == before);
  // The same file served as usual again: the queued job runs.
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 1);
  httplib::Client c("127.0.0.1", server.port());
  CHECK(json::parse(c.Get("/api/v1/health")->body).at("read_only") == false);
  CHECK(test::wait_for([&] { return json::parse(c.Get("/api/v1/jobs/2")->body).at("state") == "succeeded"; }, 180));
}

TEST_CASE("a database on a read-only file system is served read-only without being asked",
          "[e2e][http][read-only]") {
  test::ServiceDir dir("read-only-mount");
  const TmpfsMount mount(dir.path / "ro");
  if (!mount.mounted) {
    WARN("cannot mount a tmpfs here (not root, or no CAP_SYS_ADMIN): the read-only file system is not tested");
    return;
  }
  const std::string db = (mount.path / "jobs.db").string(), data = (mount.path / "data").string();
  make_jobs(db, data, dir.path / "make.log");
  CHECK_FALSE(fs::exists(db + "-wal"));  // a clean stop checkpoints the log and removes it
  REQUIRE(mount.remount_read_only());
  test::ServerProcess server(db, data, (dir.path / "serve.log").string(), 2);
  check_read_only_server(server, "cannot be written");
  CHECK_THAT(server.log_text(), Catch::Contains("picture not cached"));
  // A database that is not there cannot be made on a read-only file system: the server says so and stops.
  const std::string missing = (mount.path / "none.db").string();
  CHECK_THROWS_WITH(test::ServerProcess(missing, data, (dir.path / "missing.log").string(), 0),
                    Catch::Contains("cannot open database") && Catch::Contains(missing));
}

// What HTTP clients send that cpp-httplib does not take on its own, through the real `ballast serve`: a
// POST with no body at all (curl -X POST, the way a user cancels), a method a path does not allow (405
// with Allow), and a job body that is not JSON (415).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <string>

#include "server_process.hpp"
#include "server_test_support.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

// Sends `request` as it is over a fresh connection and returns everything the server answers.
std::string raw_exchange(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
  REQUIRE(::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size()));
  std::string reply;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;)
    reply.append(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  return reply;
}

}  // namespace

TEST_CASE("a body-less POST cancels, a wrong method is 405 with Allow, a text body is 415", "[e2e][http]") {
  test::ServiceDir dir("e2e-http-edges");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0);  // no workers
  httplib::Client c("127.0.0.1", server.port());
  const auto created =
      c.Post("/api/v1/jobs", test::job_data("tiny_repose_job.json").dump(), "application/json");
  REQUIRE(created);
  REQUIRE(created->status == 201);
  const std::string url = json::parse(created->body).at("url");

  // No Content-Length, no body, connection closed by the client's "Connection: close".
  const std::string cancelled = raw_exchange(
      server.port(), "POST " + url + "/cancel HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  INFO(cancelled);
  CHECK_THAT(cancelled, Catch::StartsWith("HTTP/1.1 200"));
  CHECK_THAT(cancelled, Catch::Contains("\"state\": \"cancelled\""));

  const auto deleted = c.Delete(url.c_str());
  REQUIRE(deleted);
  CHECK(deleted->status == 405);
  CHECK(deleted->get_header_value("Allow") == "GET");
  const auto put_cancel = c.Put((url + "/cancel").c_str(), "", "application/json");
  REQUIRE(put_cancel);
  CHECK(put_cancel->status == 405);
  CHECK(put_cancel->get_header_value("Allow") == "POST");
  CHECK(c.Delete("/api/v1/nowhere")->status == 404);

  const auto text = c.Post("/api/v1/jobs", R"({"kind": "repose"})", "text/plain");
  REQUIRE(text);
  CHECK(text->status == 415);
  CHECK_THAT(text->body, Catch::Contains("application/json"));
  const auto with_charset =
      c.Post("/api/v1/jobs", R"({"kind": "sculpture"})", "application/json; charset=utf-8");
  REQUIRE(with_charset);
  CHECK(with_charset->status == 400);  // read as JSON, refused for its kind
  CHECK(server.alive());
}

TEST_CASE("a full queue answers 429 with Retry-After, and takes jobs again once one is done", "[e2e][http]") {
  test::ServiceDir dir("e2e-queue-full");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0,
                             {"--max-queued-jobs", "2"});
  httplib::Client c("127.0.0.1", server.port());
  const std::string body = test::job_data("tiny_repose_job.json").dump();
  std::string first_url;
  for (int k = 0; k < 2; ++k) {
    const auto r = c.Post("/api/v1/jobs", body, "application/json");
    REQUIRE(r);
    CHECK(r->status == 201);
    if (k == 0) first_url = json::parse(r->body).at("url");
  }
  const auto full = c.Post("/api/v1/jobs", body, "application/json");
  REQUIRE(full);
  CHECK(full->status == 429);
  CHECK(full->get_header_value("Retry-After") == "60");
  CHECK_THAT(full->body, Catch::Contains("--max-queued-jobs"));
  REQUIRE(c.Post((first_url + "/cancel").c_str(), "", "application/json")->status == 200);
  const auto again = c.Post("/api/v1/jobs", body, "application/json");
  REQUIRE(again);
  CHECK(again->status == 201);
}

TEST_CASE("a full disk fails the write with 503 and its reason; reads go on, and writes once there is room",
          "[e2e][http][disk]") {
  test::ServiceDir dir("http-disk");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0);
  httplib::Client c("127.0.0.1", server.port());
  const std::string job = test::job_data("tiny_repose_job.json").dump();
  REQUIRE(c.Post("/api/v1/jobs", job, "application/json")->status == 201);
  // The disk is full from here on: no file of the server may grow (prlimit sets RLIMIT_FSIZE of the running
  // process; the server ignores SIGXFSZ, so the write fails with EFBIG instead of killing it).
  std::uintmax_t largest = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path)) {
    if (entry.is_regular_file()) largest = std::max(largest, entry.file_size());
  }
  const std::string limit = "prlimit --pid " + std::to_string(server.pid()) + " --fsize=";
  REQUIRE(std::system((limit + std::to_string(largest) + ":unlimited").c_str()) == 0);  // soft:hard
  int full = 0;
  for (int k = 0; k < 200 && full == 0; ++k) {
    const auto r = c.Post("/api/v1/jobs", job, "application/json");
    REQUIRE(r);
    if (r->status == 503) {
      ++full;
      INFO(r->body);
      CHECK_THAT(json::parse(r->body).at("detail").get<std::string>(),
                 Catch::Contains("full") || Catch::Contains("I/O"));
    } else {
      CHECK(r->status == 201);
    }
  }
  CHECK(full == 1);
  REQUIRE(server.alive());
  const auto read = c.Get("/api/v1/jobs/1");
  REQUIRE(read);
  CHECK(read->status == 200);
  REQUIRE(std::system((limit + "unlimited:unlimited").c_str()) == 0);
  const auto again = c.Post("/api/v1/jobs", job, "application/json");
  REQUIRE(again);
  CHECK(again->status == 201);
}

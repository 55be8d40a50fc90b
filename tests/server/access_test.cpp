// Writes behind a token: `ballast serve --token-file` answers a write without the token, or with another,
// 401 with WWW-Authenticate, and takes it with the token; reads stay open unless --token-reads; a host
// beyond loopback is refused without a token; the token never reaches the log.
#include <catch2/catch.hpp>
#include <fstream>

#include "cli/cli_test_support.hpp"
#include "server/api_server.hpp"
#include "server_process.hpp"
#include "server_test_support.hpp"

using namespace ballast;
using nlohmann::json;

namespace {

constexpr const char* kToken = "s3cret-token-of-24-chars";

std::string token_file(const test::ServiceDir& dir) {
  const std::string path = (dir.path / "token").string();
  std::ofstream(path) << kToken << "\n";
  return path;
}

httplib::Headers bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }

}  // namespace

TEST_CASE("the bearer comparison takes the token and nothing else", "[server][access]") {
  CHECK(server::bearer_matches("Bearer abc", "abc"));
  CHECK_FALSE(server::bearer_matches("Bearer abd", "abc"));
  CHECK_FALSE(server::bearer_matches("Bearer abcd", "abc"));
  CHECK_FALSE(server::bearer_matches("bearer abc", "abc"));
  CHECK_FALSE(server::bearer_matches("Bearer ", ""));
  CHECK_FALSE(server::bearer_matches("", "abc"));
}

TEST_CASE("with --token-file every write needs the token; reads stay open", "[server][access][e2e]") {
  test::ServiceDir dir("access");
  const std::string file = token_file(dir);
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0,
                             {"--token-file", file});
  httplib::Client c("127.0.0.1", server.port());
  const std::string job = test::job_data("tiny_repose_job.json").dump();

  const auto none = c.Post("/api/v1/jobs", job, "application/json");
  REQUIRE(none);
  CHECK(none->status == 401);
  CHECK(none->get_header_value("WWW-Authenticate").rfind("Bearer", 0) == 0);
  CHECK(json::parse(none->body).at("title") == "Unauthorized");
  const auto wrong = c.Post("/api/v1/jobs", bearer("not-the-token-at-all-123"), job, "application/json");
  REQUIRE(wrong);
  CHECK(wrong->status == 401);
  const auto bodyless = c.Post("/api/v1/jobs/1/cancel");  // a body-less POST is guarded too
  REQUIRE(bodyless);
  CHECK(bodyless->status == 401);
  const auto listed = c.Get("/api/v1/jobs");
  REQUIRE(listed);
  CHECK(json::parse(listed->body).at("total") == 0);  // nothing was written

  const auto right = c.Post("/api/v1/jobs", bearer(kToken), job, "application/json");
  REQUIRE(right);
  CHECK(right->status == 201);
  const auto read = c.Get("/api/v1/jobs/1");
  REQUIRE(read);
  CHECK(read->status == 200);
  const auto cancel = c.Post("/api/v1/jobs/1/cancel", bearer(kToken), "", "application/json");
  REQUIRE(cancel);
  CHECK(cancel->status == 200);

  // ballast submit takes the token from a file.
  test::TempDir temp("access-submit");
  const std::string request = (temp.path / "job.json").string();
  std::ofstream(request) << job;
  const test::Outcome refused = test::run_ballast(temp, {"submit", request, "--server", server.url()});
  CHECK(refused.exit_code != 0);
  CHECK_THAT(refused.err, Catch::Contains("401"));
  const test::Outcome taken =
      test::run_ballast(temp, {"submit", request, "--server", server.url(), "--token-file", file});
  INFO(taken.err);
  CHECK(taken.exit_code == 0);
  CHECK_THAT(server.log_text(), !Catch::Contains(kToken));
}

TEST_CASE("with --token-reads the API's reads need the token, the page's files do not",
          "[server][access][e2e]") {
  test::ServiceDir dir("access-reads");
  test::ServerProcess server(dir.db(), dir.data(), (dir.path / "serve.log").string(), 0,
                             {"--token-file", token_file(dir), "--token-reads"});
  httplib::Client c("127.0.0.1", server.port());
  const auto closed = c.Get("/api/v1/jobs");
  REQUIRE(closed);
  CHECK(closed->status == 401);
  const auto open = c.Get("/api/v1/jobs", bearer(kToken));
  REQUIRE(open);
  CHECK(open->status == 200);
  const auto page = c.Get("/index.html");
  REQUIRE(page);
  CHECK(page->status == 200);
}

TEST_CASE("a host beyond loopback is refused without a token, and a short token is refused",
          "[server][access]") {
  test::ServiceDir dir("access-host");
  test::TempDir temp("access-host");
  const test::Outcome open = test::run_ballast(
      temp, {"serve", "--host", "0.0.0.0", "--port", "0", "--db", dir.db(), "--data", dir.data()});
  CHECK(open.exit_code == 2);
  CHECK_THAT(open.err, Catch::Contains("--token-file"));
  const std::string short_token = (dir.path / "short").string();
  std::ofstream(short_token) << "abc\n";
  const test::Outcome weak = test::run_ballast(
      temp, {"serve", "--port", "0", "--db", dir.db(), "--data", dir.data(), "--token-file", short_token});
  CHECK(weak.exit_code == 2);
  CHECK_THAT(weak.err, Catch::Contains("16 characters"));
}

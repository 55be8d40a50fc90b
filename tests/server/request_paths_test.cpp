// File names in job requests: a request may name only STL files inside the server's DATA/stl/. Checked
// the way POST /api/v1/jobs checks a body (validate_job_request, then Service::submit) and mapped to HTTP
// by the one mapping of problem.cpp; and again when a run starts, since the folder may change meanwhile.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "jobs/data_folder.hpp"
#include "jobs/jobs_test_support.hpp"
#include "jobs/repose_runner.hpp"
#include "jobs/service.hpp"
#include "server/problem.hpp"
#include "server/request_validation.hpp"
#include "scene/repose_config.hpp"
#include "scene/sha256.hpp"

using namespace ballast;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kStone = std::string(BALLAST_TEST_DATA) + "/sleeper.stl";

/// A repose job on the tiny config whose stone is `shape` (an object with "stl").
json stone_job(const json& shape) {
  json request = test::job_data("tiny_repose_job.json");
  request["repose"]["shape"] = shape;
  return request;
}

json stl_shape(const std::string& name) { return {{"stl", name}, {"scale", 0.1}, {"spheres", 5}}; }

/// What POST /api/v1/jobs does with a body: validation, then submission (which checks the files).
std::int64_t post(jobs::Service& service, const json& request) {
  return service.submit(server::validate_job_request(request.dump()));
}

/// The problem POST would answer with, or status 201 when it is accepted.
server::Problem refusal(jobs::Service& service, const json& request) {
  try {
    post(service, request);
  } catch (...) {
    return server::problem_from_current_exception();
  }
  return {201, "accepted", "", json::array()};
}

/// A service without workers (nothing runs) over a data folder whose stl/ holds stone.stl and a folder.
struct Fixture {
  test::ServiceDir dir;
  fs::path stl;
  jobs::Service service;
  explicit Fixture(const std::string& name)
      : dir(name), stl(jobs::stl_folder(dir.data())), service({dir.db(), dir.data(), 0}) {
    service.start();  // makes DATA/stl
    fs::copy_file(kStone, stl / "stone.stl");
    fs::create_directories(stl / "sub");
    fs::copy_file(kStone, stl / "sub" / "deep.stl");
  }
};

void check_refused(const server::Problem& p, const std::string& pointer, const std::string& reason) {
  INFO(p.detail);
  CHECK(p.status == 400);
  REQUIRE(p.errors.size() == 1);
  CHECK(p.errors.at(0).at("pointer") == pointer);
  CHECK_THAT(p.errors.at(0).at("detail").get<std::string>(), Catch::Contains(reason));
  CHECK_THAT(p.detail, Catch::StartsWith(pointer + ": "));
}

}  // namespace

TEST_CASE("a request names STL files relative to DATA/stl, and those are accepted", "[server][paths]") {
  Fixture f("paths-ok");
  for (const char* name : {"stone.stl", "sub/deep.stl", "./stone.stl"}) {
    INFO(name);
    const std::int64_t id = post(f.service, stone_job(stl_shape(name)));
    // Stored as given, relative: the data folder may move with its database.
    CHECK(json::parse(f.service.store().job(id)->request).at("repose").at("shape").at("stl") == name);
  }
  // A link inside the folder to a file inside it is fine.
  fs::create_symlink("sub/deep.stl", f.stl / "alias.stl");
  CHECK(refusal(f.service, stone_job(stl_shape("alias.stl"))).status == 201);
  // Templates name files the same way.
  json request = test::job_data("tiny_repose_job.json");
  request["repose"]["templates"] = {{"block", {{"stl", "stone.stl"}, {"scale", 0.1}, {"fill_spheres", 5}}}};
  request["repose"]["shape"] = "block";
  CHECK(refusal(f.service, request).status == 201);
}

TEST_CASE("absolute paths, '..' and links out of DATA/stl are refused at submission with the pointer",
          "[server][paths]") {
  Fixture f("paths-refused");
  // A good STL file outside the folder, by absolute path: refused although it would load.
  check_refused(refusal(f.service, stone_job(stl_shape(kStone))), "/repose/shape/stl", "absolute path");
  check_refused(refusal(f.service, stone_job(stl_shape("/etc/passwd"))), "/repose/shape/stl",
                "absolute path");
  check_refused(refusal(f.service, stone_job(stl_shape("../jobs.db"))), "/repose/shape/stl", "'..'");
  check_refused(refusal(f.service, stone_job(stl_shape("../../../../../../etc/passwd"))), "/repose/shape/stl",
                "'..'");
  // Even a '..' that would come back inside: the rule is simple to state and to check.
  check_refused(refusal(f.service, stone_job(stl_shape("sub/../stone.stl"))), "/repose/shape/stl", "'..'");
  // Links that lead out, to a file and to a folder.
  fs::create_symlink(kStone, f.stl / "outside.stl");
  check_refused(refusal(f.service, stone_job(stl_shape("outside.stl"))), "/repose/shape/stl",
                "symbolic link");
  fs::create_symlink(fs::path(BALLAST_TEST_DATA), f.stl / "tests");
  check_refused(refusal(f.service, stone_job(stl_shape("tests/sleeper.stl"))), "/repose/shape/stl",
                "symbolic link");
  // A template's file, its name escaped in the pointer as RFC 6901 says.
  json request = test::job_data("tiny_repose_job.json");
  request["repose"]["templates"] = {{"a/b", {{"stl", "/etc/hostname"}}}};
  request["repose"]["shape"] = "a/b";
  check_refused(refusal(f.service, request), "/repose/templates/a~1b/stl", "absolute path");
  // Nothing refused was stored.
  CHECK(f.service.store().count_rows("jobs") == 0);
}

TEST_CASE("a missing file is a 400 at submission, not a failed run later; the working folder is not searched",
          "[server][paths]") {
  Fixture f("paths-missing");
  check_refused(refusal(f.service, stone_job(stl_shape("no_such_stone.stl"))), "/repose/shape/stl",
                "no file 'no_such_stone.stl' in the server's STL folder");
  check_refused(refusal(f.service, stone_job(stl_shape("sub"))), "/repose/shape/stl", "not a regular file");
  // A file that exists relative to the server's working folder but not in DATA/stl.
  const fs::path here = fs::current_path() / ("ballast-paths-cwd-" + std::to_string(::getpid()) + ".stl");
  fs::copy_file(kStone, here, fs::copy_options::overwrite_existing);
  const auto p = refusal(f.service, stone_job(stl_shape(here.filename().string())));
  fs::remove(here);
  check_refused(p, "/repose/shape/stl", "no file");
  // The file exists but is no stone: the reader's reason, under the same pointer's object.
  std::ofstream(f.stl / "junk.stl") << "not an STL file";
  const auto junk = refusal(f.service, stone_job(stl_shape("junk.stl")));
  CHECK(junk.status == 400);
  CHECK_THAT(junk.errors.at(0).at("pointer").get<std::string>(), Catch::StartsWith("/repose/shape"));
  CHECK(f.service.store().count_rows("jobs") == 0);
}

TEST_CASE("a run checks its files again when it starts, and reads them from DATA/stl", "[server][paths]") {
  test::ServiceDir dir("paths-run");
  const fs::path stl = jobs::stl_folder(dir.data());
  fs::create_directories(stl);
  fs::copy_file(kStone, stl / "stone.stl");
  const json config = stone_job(stl_shape("stone.stl")).at("repose");
  // Built from DATA/stl (a wrong folder would fail on the file): a set stop flag then stops it before the
  // first step, so no DEM run is needed to show it.
  std::atomic<bool> stop{true};
  CHECK_THROWS_AS(jobs::run_repose(config, dir.data(), 1, &stop, {}), engine::RunCancelled);
  // The stone is swapped for a link out of the folder after submission: a failed run with the reason.
  fs::remove(stl / "stone.stl");
  fs::create_symlink(kStone, stl / "stone.stl");
  stop = false;
  const jobs::RunOutcome outcome = jobs::run_repose(config, dir.data(), 1, &stop, {});
  CHECK(outcome.state == jobs::RunState::Failed);
  CHECK_THAT(outcome.error, Catch::Contains("/shape/stl") && Catch::Contains("symbolic link"));
  CHECK_FALSE(fs::exists(jobs::run_folder(dir.data(), 1)));

  // Made, the run's config.json names the stone from its own folder, so that `ballast repose` on it (a
  // user's, or a Slurm node's) reads the very stone.
  fs::remove(stl / "stone.stl");
  fs::copy_file(kStone, stl / "stone.stl");
  const jobs::RunOutcome made = jobs::run_repose(config, dir.data(), 1, &stop, {});
  REQUIRE(made.state == jobs::RunState::Succeeded);
  const auto written = scene::read_repose_config((jobs::run_folder(dir.data(), 1) / "config.json").string());
  CHECK(json::parse(written.bytes).at("shape").at("stl") == "../../stl/stone.stl");
  CHECK(json::parse(made.result).at("config_sha256") == scene::sha256_hex(written.bytes));
}

// A job moved to another machine: a tiny calibration is exported mid-run with scripts/export-job (results
// and the checkpoints of the runs under way), the first server dies, the export is restored into a new
// database and data folder with `ballast restore`, and a second server finishes the job. Its surface, optimum
// and verification must be the very ones of an uninterrupted run, the runs that had finished must keep their
// results and times, and a run that was under way must resume from its checkpoint.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "calibration_helpers.hpp"
#include "jobs/store.hpp"
#include "server_process.hpp"

using namespace ballast;
using namespace ballast::test;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("a calibration exported mid-run and restored elsewhere finishes as if never moved", "[e2e][move]") {
  const json reference = uninterrupted_calibration("move-reference");

  ServiceDir first("move-first"), second("move-second");
  const fs::path exported = first.path / "export";
  std::map<std::int64_t, std::string> finished_before;
  {
    // Checkpoints every 0.2 s of wall time, so that a run under way has one to carry.
    ServerProcess server(first.db(), first.data(), (first.path / "serve.log").string(), 2,
                         {"--checkpoint-interval", "0.2"});
    httplib::Client c("127.0.0.1", server.port());
    REQUIRE(c.Post("/api/v1/jobs", small_calibration().dump(), "application/json")->status == 201);
    // Until some runs have finished and one under way has written a checkpoint.
    const auto under_way_with_checkpoint = [&] {
      const json runs = get(c, "/api/v1/jobs/1/runs").at("runs");
      int succeeded = 0;
      bool checkpoint = false;
      for (const json& r : runs) {
        succeeded += r.at("state") == "succeeded";
        const fs::path file = fs::path(first.data()) / "runs" / std::to_string(r.at("id").get<int>()) / "checkpoint.bin";
        checkpoint = checkpoint || (r.at("state") == "running" && fs::exists(file));
      }
      return succeeded >= 3 && checkpoint;
    };
    REQUIRE(wait_for(under_way_with_checkpoint, 600));
    const std::string command = std::string(BALLAST_SOURCE_DIR) + "/scripts/export-job " + server.url() + " 1 " +
                                exported.string() + " --data " + first.data() + " > " +
                                (first.path / "export.log").string() + " 2>&1";
    REQUIRE(run_shell(command) == 0);
    server.stop(SIGKILL);  // the machine is gone
  }
  // What the export says had finished.
  const json exported_runs = json::parse(file_text(exported / "runs.json"));
  for (const json& r : exported_runs) {
    if (r.at("state") == "succeeded") finished_before[r.at("id")] = r.at("finished_at");
  }
  REQUIRE(finished_before.size() >= 3);
  REQUIRE_FALSE(fs::is_empty(exported / "checkpoints"));

  const fs::path restore_log = second.path / "restore.log";
  REQUIRE(run_shell(std::string(BALLAST_EXE) + " restore " + exported.string() + " --db " + second.db() +
                    " --data " + second.data() + " > " + restore_log.string() + " 2>&1") == 0);
  INFO(file_text(restore_log));
  CHECK(file_text(restore_log).find("with a checkpoint") != std::string::npos);
  // Restoring twice into one database is refused, naming the job.
  CHECK(run_shell(std::string(BALLAST_EXE) + " restore " + exported.string() + " --db " + second.db() +
                  " --data " + second.data() + " > " + restore_log.string() + " 2>&1") == 1);
  CHECK(file_text(restore_log).find("job 1 is already in this database") != std::string::npos);

  ServerProcess server(second.db(), second.data(), (second.path / "serve.log").string());
  httplib::Client c("127.0.0.1", server.port());
  REQUIRE(wait_for([&] { return final_state(get(c, "/api/v1/jobs/1").at("state")); }, 600));
  const json moved = comparable(c);
  CHECK(moved.at("state") == "succeeded");
  CHECK(moved.at("result") == reference.at("result"));
  CHECK(moved.at("surface") == reference.at("surface"));
  // The runs finished on the first machine kept their results and times; at least one run resumed there
  // from the checkpoint it carried.
  const std::map<std::int64_t, std::string> finished_after = finished_runs(second.db());
  for (const auto& [id, at] : finished_before) CHECK(finished_after.at(id) == at);
  int resumed = 0;
  std::string warnings;
  const json runs = get(c, "/api/v1/jobs/1/runs");  // named: a loop over a temporary's member dangles
  for (const json& r : runs.at("runs")) {
    const json run = get(c, "/api/v1/runs/" + std::to_string(r.at("id").get<int>()));
    resumed += run.at("result").value("checkpoint_resumes", 0) > 0;
    for (const json& w : run.at("result").value("warnings", json::array())) warnings += w.dump() + "\n";
  }
  INFO(warnings);
  CHECK(resumed >= 1);
}

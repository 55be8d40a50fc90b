// `ballast restore`: a job exported by scripts/export-job put back into a service database, so that a
// calibration outlives the machine it started on.
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/service_commands.hpp"
#include "engine/simulation.hpp"
#include "jobs/errors.hpp"
#include "jobs/job_restore.hpp"
#include "jobs/sqlite.hpp"

namespace ballast::cli {

int restore_command(const std::vector<std::string>& args) {
  std::string export_dir, database = "ballast.db", data_dir = "ballast-data";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      if (!export_dir.empty()) throw UsageError("restore: one export folder, not '" + export_dir + "' and '" + a + "'");
      export_dir = a;
      continue;
    }
    if (i + 1 == args.size()) throw UsageError("restore: " + a + " needs a value (or is not an option)");
    const std::string& v = args[++i];
    if (a == "--db") {
      database = v;
    } else if (a == "--data") {
      data_dir = v;
    } else {
      throw UsageError("restore: unknown option '" + a + "'");
    }
  }
  if (export_dir.empty()) throw UsageError("restore: give the export folder (scripts/export-job's DIR)");
  if (!std::filesystem::is_directory(export_dir)) throw UsageError("restore: '" + export_dir + "' is not a folder");
  try {
    jobs::Store store(database);
    const jobs::RestoreSummary s = jobs::restore_job(store, export_dir, data_dir);
    std::cout << "restore: job " << s.job_id << " (" << s.job_state << ") into " << database << ": "
              << s.runs_finished << " finished run(s) as they were, " << s.runs_queued << " queued ("
              << s.checkpoints << " with a checkpoint)" << (s.surface ? ", its surface" : "") << "\n";
    if (s.engine_version != engine::engine_version()) {
      std::cout << "restore: the job was accepted by engine " << s.engine_version << ", this build is "
                << engine::engine_version() << ": serve it with a build of that version so that its runs do "
                << "not mix engines\n";
    }
  } catch (const jobs::RestoreError& error) {
    std::cerr << "restore: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const jobs::Conflict& error) {
    std::cerr << "restore: " << error.what() << "\n";
    return kExitFailure;
  } catch (const jobs::StoreError& error) {
    std::cerr << "restore: " << database << ": " << error.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace ballast::cli

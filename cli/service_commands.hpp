#pragma once
/// The job service's subcommands: the server, and the client side for scripts (submit, status).
#include <string>
#include <vector>

namespace ballast::cli {

/// `ballast serve [--db FILE] [--port N] [--host H] [--workers N] [--data DIR]`: runs until SIGINT/SIGTERM.
int serve_command(const std::vector<std::string>& args);
/// `ballast submit REQUEST.json [--wait] [--server URL]`: posts a job; with --wait follows it to the end.
int submit_command(const std::vector<std::string>& args);
/// `ballast restore EXPORT_DIR [--db FILE] [--data DIR]`: a job exported by scripts/export-job put back.
int restore_command(const std::vector<std::string>& args);
/// `ballast task --data DIR --runs-file FILE [--index N]`: one array task of the Slurm executor.
int task_command(const std::vector<std::string>& args);
/// `ballast status ID [--server URL]`: prints a job.
int status_command(const std::vector<std::string>& args);

}  // namespace ballast::cli

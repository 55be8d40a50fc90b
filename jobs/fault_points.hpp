#pragma once
/// Named places where a test makes the server die on purpose, as a power cut would, in windows too narrow
/// to hit with a kill from outside (a run's commit, the surface fit inside the last run's transaction).
/// BALLAST_FAULT=NAME in the environment kills the process with SIGKILL at that point's first passage.
namespace ballast::jobs {

/// Dies here if BALLAST_FAULT names this point: "run-commit-before", "run-commit-inside",
/// "run-commit-after", "surface-fit", "verification-report".
void fault_point(const char* name);

}  // namespace ballast::jobs

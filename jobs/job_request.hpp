#pragma once
/// A job request (schemas/job_request.schema.json and one schema per kind) with every default filled in,
/// and the plain structs the pipeline works from. The server has validated the shape against the schema;
/// here come the checks a schema cannot make (limits in order, a parameter named twice, a lab data set
/// that has no spread) and the defaults (the seed paper's Table 1 limits and lab target).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "jobs/job_types.hpp"

namespace ballast::jobs {

/// The three calibrated contact parameters, in the order of the repose config's "parameters".
inline const std::vector<std::string> kParameterNames = {"restitution", "static_friction", "rolling_friction"};

/// One factor of a calibration: which parameter it moves and between which limits.
struct FactorSpec {
  std::string letter;     ///< "A", "B", ...
  std::string parameter;  ///< one of kParameterNames
  double low = 0.0, high = 1.0;
};

/// The angle the runs should reach.
struct TargetSpec {
  double mean_deg = 39.78;      ///< the seed paper's lab mean (Table 2)
  double tolerance_deg = 1.27;  ///< half-width of the band: the lab's standard error
  std::vector<double> lab_angles_deg;  ///< each lab test's angle when raw lab data were given
  std::optional<double> lab_sd_deg;    ///< their spread
  std::string source;                  ///< "target" or "lab"
};

/// What a verification (a stage, or a job of its own) runs and tests.
struct VerificationSpec {
  int repeats = 3;
  double margin_deg = 0.0;   ///< TOST equivalence margin
  double alpha = 0.05;       ///< of each one-sided test
  double confidence = 0.95;  ///< of the t test's interval
};

/// A normalised request: the kind, the full JSON (stored as the job's input) and its parsed parts.
struct JobRequest {
  JobKind kind = JobKind::Repose;
  std::string name;
  std::int64_t priority = 0;
  nlohmann::json full;    ///< every default filled in
  nlohmann::json repose;  ///< the repose config shared by every run
  nlohmann::json lateral;  ///< a lateral job's test config (its runs' parameters and seed put in per run)
  /// Measured lateral rounds (a measured data set of kind `lateral` tests, as given, checked) that the
  /// lateral run's curve is set beside; null without.
  nlohmann::json measured;
  nlohmann::json parameters;  ///< restitution, static_friction, rolling_friction (and rolling_model)
  std::vector<FactorSpec> factors;  ///< calibration
  TargetSpec target;                ///< verification and calibration
  VerificationSpec verification;    ///< verification and calibration
  /// A loop's measured data set (as given, checked), seeds, alpha and knobs: in `full` ("data", "seeds",
  /// "first_seed", "alpha", "catalogue", "knobs", "free"); the model is `repose` with `parameters`.
  /// The folder the request's STL names are relative to (the server's DATA/stl/), set by the service before
  /// it plans a loop's runs, whose data set is built again from it; empty until then.
  std::filesystem::path stl_dir;
};

/// Fills the defaults and checks what the schema cannot; throws RequestError with the JSON pointer.
/// `doc` must already satisfy the kind's schema (the server checks that first). File names in the repose
/// config are checked for form only (relative, no '..'; data_folder.hpp), and a config that names files is
/// not opened here: check_request_files does that against the server's STL folder.
JobRequest normalise_request(const nlohmann::json& doc);

/// Checks that every file the request's repose config names is inside `stl_dir` (DATA/stl/) and exists, and
/// builds the config with them. Service::submit calls it; throws RequestError ("/repose/shape/stl: ...").
void check_request_files(const JobRequest& request, const std::filesystem::path& stl_dir);

/// Reads a stored normalised request back (the pipeline's view of a job).
JobRequest stored_request(const std::string& full_json);

/// The repose config of one run: the shared config with the run's parameters and seed.
nlohmann::json run_config(const JobRequest& request, const nlohmann::json& parameters, std::int64_t seed);

/// The lateral config of a lateral job's run: its config with the run's parameters and seed.
nlohmann::json lateral_run_config(const JobRequest& request, const nlohmann::json& parameters, std::int64_t seed);

/// Whether a calibration ends with a lateral resistance test at its optimum (its request has "lateral").
bool ends_with_lateral(const JobRequest& request);

/// The seed of the shared repose config (its "seed", default 1; a lateral job's, its lateral config's).
std::int64_t base_seed(const JobRequest& request);

}  // namespace ballast::jobs

// Which runs a job makes: the design of a calibration in actual parameter values, the repeats of a
// verification, the single run of a repose job.
#include <Eigen/Dense>
#include <map>

#include "jobs/pipeline.hpp"
#include "stats/design.hpp"
#include "stats/errors.hpp"
#include "stats/factor.hpp"

namespace ballast::jobs {

using nlohmann::json;

namespace {

// Verification seeds start here above the base seed, far from the replicates' base + r.
constexpr std::int64_t kVerificationSeedOffset = 1000;

std::vector<stats::Factor> stats_factors(const std::vector<FactorSpec>& specs) {
  std::vector<stats::Factor> factors;
  for (const FactorSpec& f : specs) factors.push_back({f.letter, f.parameter, "", f.low, f.high});
  return factors;
}

stats::Design design_of(const JobRequest& r) {
  const json& d = r.full.at("design");
  const std::vector<stats::Factor> factors = stats_factors(r.factors);
  const int centre = d.at("center_points").get<int>();
  const std::string type = d.at("type").get<std::string>();
  stats::Design design;
  if (type == "bbd") {
    design = stats::box_behnken(factors, centre);
  } else if (type == "ccd") {
    // Circumscribed axial points would leave the limits (a restitution above 1), so only these two.
    const bool inscribed = d.at("ccd").get<std::string>() == "inscribed";
    design = stats::central_composite(factors, inscribed ? stats::CompositeKind::Inscribed : stats::CompositeKind::FaceCentred,
                                      centre);
  } else {
    design = stats::full_factorial(factors, d.at("levels").get<int>(), centre);
  }
  return stats::randomized(std::move(design), d.at("seed").get<std::uint64_t>());
}

}  // namespace

std::string first_stage(JobKind kind) {
  switch (kind) {
    case JobKind::Repose: return "single";
    case JobKind::Verification: return "verification";
    case JobKind::Calibration: return "design";
    case JobKind::Loop: return "predictions";
    case JobKind::Lateral: return "single";
  }
  return "single";
}

std::vector<RunPlan> first_stage_runs(const JobRequest& r) {
  const std::int64_t seed = base_seed(r);
  if (r.kind == JobKind::Repose) {
    return {{"single", r.parameters.dump(), seed, run_config(r, r.parameters, seed).dump(), "{}"}};
  }
  if (r.kind == JobKind::Lateral) {
    RunPlan run = lateral_stage_runs(r, r.parameters).at(0);
    run.stage = "single";
    return {run};
  }
  if (r.kind == JobKind::Verification) return verification_runs(r, r.parameters);
  if (r.kind == JobKind::Loop) return loop_prediction_runs(r);
  const stats::Design design = design_of(r);
  const Eigen::MatrixXd actual = design.actual();
  const int replicates = r.full.at("design").at("replicates").get<int>();
  std::vector<RunPlan> runs;
  // A point the design holds more than once (the centre points) is a replicate too: its k-th occurrence
  // takes seeds past those of the earlier ones, so that no two runs of the job are the same fill. (With the
  // same config and seed a run is the same run, bit for bit; the pure error and lack of fit would count
  // copies as independent tests.) A point held once keeps the seeds base + replicate.
  std::map<std::vector<double>, int> occurrences;
  for (Eigen::Index i = 0; i < actual.rows(); ++i) {
    const Eigen::RowVectorXd row = design.coded.row(i);
    const int occurrence = occurrences[std::vector<double>(row.data(), row.data() + row.size())]++;
    const std::int64_t first = seed + static_cast<std::int64_t>(occurrence) * replicates;
    json parameters = r.parameters;
    json coded = json::object();
    for (std::size_t j = 0; j < r.factors.size(); ++j) {
      parameters[r.factors[j].parameter] = actual(i, static_cast<Eigen::Index>(j));
      coded[r.factors[j].letter] = design.coded(i, static_cast<Eigen::Index>(j));
    }
    for (int rep = 0; rep < replicates; ++rep) {
      const json point = {{"design_run", i + 1},
                          {"std_order", design.standard_order[static_cast<std::size_t>(i)]},
                          {"point_type", design.point_type[static_cast<std::size_t>(i)]},
                          {"coded", coded},
                          {"replicate", rep + 1}};
      runs.push_back({"design", parameters.dump(), first + rep, run_config(r, parameters, first + rep).dump(), point.dump()});
    }
  }
  return runs;
}

std::int64_t planned_run_count(const JobRequest& r) {
  if (r.kind == JobKind::Repose || r.kind == JobKind::Lateral) return 1;
  if (r.kind == JobKind::Verification) return r.verification.repeats;
  if (r.kind == JobKind::Loop) return loop_planned_run_count(r);
  const std::int64_t design = static_cast<std::int64_t>(design_of(r).coded.rows()) *
                              r.full.at("design").at("replicates").get<std::int64_t>();
  return design + r.verification.repeats + (ends_with_lateral(r) ? 1 : 0);
}

std::vector<RunPlan> lateral_stage_runs(const JobRequest& r, const json& parameters) {
  const std::int64_t seed = r.lateral.value("seed", std::int64_t{1});
  // The run's input says which test it is, so a worker or a Slurm task needs no job to know (run_test).
  json input = {{"lateral", lateral_run_config(r, parameters, seed)}};
  if (!r.measured.is_null()) input["measured"] = r.measured;
  return {{"lateral", parameters.dump(), seed, input.dump(), "{}"}};
}

std::vector<RunPlan> verification_runs(const JobRequest& r, const json& parameters) {
  std::vector<RunPlan> runs;
  const std::int64_t seed = base_seed(r) + kVerificationSeedOffset;
  for (int i = 0; i < r.verification.repeats; ++i) {
    runs.push_back({"verification", parameters.dump(), seed + i, run_config(r, parameters, seed + i).dump(),
                    json{{"repeat", i + 1}}.dump()});
  }
  return runs;
}

}  // namespace ballast::jobs

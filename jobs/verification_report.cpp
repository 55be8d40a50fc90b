// The verification report: the runs' angles against the lab, by a t test named in the report and by TOST.
#include <cmath>

#include "jobs/fault_points.hpp"
#include "jobs/pipeline.hpp"
#include "stats/errors.hpp"
#include "stats/hypothesis_tests.hpp"

namespace ballast::jobs {

using nlohmann::json;

namespace {
json number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }
}  // namespace

json verification_report(const JobRequest& r, const std::vector<RunRow>& runs) {
  fault_point("verification-report");
  std::vector<double> angles;
  json per_run = json::array();
  json warnings = json::array();
  for (const RunRow& run : runs) {
    per_run.push_back({{"run_id", run.id}, {"seed", run.seed}, {"state", state_name(run.state)},
                       {"heap", run.heap}, {"angle_of_repose_deg", run.angle_deg ? json(*run.angle_deg) : json(nullptr)}});
    if (run.state == RunState::Succeeded && run.heap && run.angle_deg) {
      angles.push_back(*run.angle_deg);
    } else {
      warnings.push_back("run " + std::to_string(run.id) + " measured no angle and is left out");
    }
  }
  if (angles.size() < 2)
    throw stats::InputError("only " + std::to_string(angles.size()) + " verification run(s) measured a heap: a t test needs 2");
  const VerificationSpec& v = r.verification;
  stats::TTestResult t;
  std::string test;
  if (!r.target.lab_angles_deg.empty()) {
    // No pairing exists between simulated seeds and lab heaps, so the two samples are independent.
    t = stats::welch_t_test(angles, r.target.lab_angles_deg, v.confidence);
    test = "two-sample Welch t test against the lab angles";
  } else {
    t = stats::one_sample_t_test(angles, r.target.mean_deg, v.confidence);
    test = "one-sample t test against the target mean";
  }
  const stats::EquivalenceResult e = stats::equivalence_test(t, v.margin_deg, v.alpha);
  const json parameters = runs.empty() ? r.parameters : json::parse(runs.front().parameters);
  json target = {{"mean_deg", r.target.mean_deg},
                 {"tolerance_deg", r.target.tolerance_deg},
                 {"source", r.target.source},
                 {"lab_n", r.target.lab_angles_deg.size()}};
  if (!r.target.lab_angles_deg.empty()) {
    // What the Welch test compared with: each lab test's angle (Eq. 2) and their spread.
    target["lab_angles_deg"] = r.target.lab_angles_deg;
    target["lab_sd_deg"] = r.target.lab_sd_deg ? json(*r.target.lab_sd_deg) : json(nullptr);
  }
  return {{"parameters", parameters},
          {"runs", per_run},
          {"angles_deg", angles},
          {"n", angles.size()},
          {"mean_deg", stats::mean_of(angles)},
          {"sd_deg", stats::sample_sd(angles)},
          {"target", target},
          {"t_test",
           {{"test", test},
            {"difference_deg", number(t.difference)},
            {"std_error_deg", number(t.std_error)},
            {"t", number(t.t)},
            {"df", number(t.df)},
            {"p", number(t.p)},
            {"confidence", t.confidence},
            {"confidence_interval_deg", {number(t.ci_low), number(t.ci_high)}}}},
          {"equivalence",
           {{"method", "two one-sided tests (Schuirmann 1987)"},
            {"margin_deg", e.margin},
            {"alpha", e.alpha},
            {"p", number(e.p)},
            {"equivalent", e.equivalent},
            {"interval_deg", {number(e.ci_low), number(e.ci_high)}},
            {"interval_confidence", 1.0 - 2.0 * e.alpha}}},
          {"in_band", std::abs(stats::mean_of(angles) - r.target.mean_deg) <= r.target.tolerance_deg},
          {"warnings", warnings}};
}

}  // namespace ballast::jobs

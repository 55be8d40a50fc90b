// A verification given raw lab data instead of a target, end to end in process with real (tiny) DEM runs:
// the target comes from the raw values, the data set is stored with the job, and the t test is Welch's
// against the lab angles.
#include <catch2/catch.hpp>
#include <fstream>

#include "jobs/service.hpp"
#include "jobs_test_support.hpp"
#include "stats/hypothesis_tests.hpp"

using namespace ballast::jobs;
using ballast::test::job_data;
using ballast::test::ServiceDir;
using ballast::test::wait_for;
using nlohmann::json;

namespace {
json lab_table2() {
  std::ifstream in(std::string(BALLAST_TEST_DATA) + "/../../examples/lab_table2.json");
  return json::parse(in);
}
}  // namespace

TEST_CASE("a verification given Table 2's raw lab data runs Welch's test against the ten lab angles",
          "[jobs][lab]") {
  json request = job_data("tiny_repose_job.json");
  request["kind"] = "verification";
  request["name"] = "tiny verification against Table 2";
  request["repeats"] = 3;
  request["lab"] = lab_table2();
  const JobRequest normalised = normalise_request(request);
  // Mean and standard error of Eqs. 2-7 from the raw H and L (the paper prints 39.78 +- 1.27).
  CHECK(normalised.target.source == "lab");
  CHECK(normalised.target.mean_deg == Approx(39.80).margin(0.005));
  CHECK(normalised.target.tolerance_deg == Approx(1.26).margin(0.005));
  REQUIRE(normalised.target.lab_angles_deg.size() == 10);
  CHECK(normalised.full.at("target").at("mean_deg") == normalised.target.mean_deg);
  CHECK(normalised.full.at("lab") == request.at("lab"));

  ServiceDir dir("lab-verification");
  Service service({dir.db(), dir.data(), 2});
  service.start();
  const std::int64_t id = service.submit(normalised);
  // The data set is in the store with its job from the start.
  const auto lab = service.store().lab_set(id);
  REQUIRE(lab);
  CHECK(lab->n == 10);
  CHECK(lab->mean_deg == normalised.target.mean_deg);
  CHECK(lab->se_deg == normalised.target.tolerance_deg);
  CHECK(lab->sd_deg == Approx(4.00).margin(0.005));
  CHECK(json::parse(lab->data) == request.at("lab"));
  CHECK_FALSE(service.store().lab_set(id + 1));

  REQUIRE(wait_for([&] { return is_final(service.store().job(id)->state); }, 240));
  const JobRow job = *service.store().job(id);
  INFO(job.error);
  REQUIRE(job.state == JobState::Succeeded);
  // Read back as the API serves it: the stored request (GET /jobs/{id} "request") and the report ("result").
  const json stored = json::parse(job.request);
  CHECK(stored.at("target").at("source") == "lab");
  CHECK(stored.at("lab") == request.at("lab"));
  const json report = json::parse(job.result).at("verification");
  CHECK(report.at("t_test").at("test") == "two-sample Welch t test against the lab angles");
  CHECK(report.at("target").at("lab_n") == 10);
  CHECK(report.at("target").at("lab_angles_deg") == json(normalised.target.lab_angles_deg));
  CHECK(report.at("target").at("mean_deg") == normalised.target.mean_deg);
  // The figures are Welch's on the runs' angles against the lab's, not a one-sample test against the mean.
  std::vector<double> angles;
  for (const RunRow& r : service.store().runs_of(id)) {
    if (r.heap && r.angle_deg) angles.push_back(*r.angle_deg);
  }
  REQUIRE(angles.size() == report.at("n").get<std::size_t>());
  const auto welch = ballast::stats::welch_t_test(angles, normalised.target.lab_angles_deg, 0.95);
  CHECK(report.at("t_test").at("df").get<double>() == Approx(welch.df).epsilon(1e-12));
  CHECK(report.at("t_test").at("p").get<double>() == Approx(welch.p).epsilon(1e-12));
  // TOST within the lab's own spread by default.
  CHECK(report.at("equivalence").at("margin_deg").get<double>() == Approx(4.00).margin(0.005));
}

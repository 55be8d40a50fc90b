// A loop job of the service (kind "loop"): the same data set, model, seeds and knob through the queue and
// through `ballast loop --json` on the command line must give the same report, to the last bit of every
// residual, test, candidate and added effect. The data set is engine-made (`ballast synth`, tiny heaps at
// two lift speeds) with an undeclared floor friction of 0.25 against the declared 0.52, which these seeds
// name (the cli test of the loop shows the same on a larger set), so all three stages run: predictions,
// sensitivities, and the effect added.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>

#include "jobs/errors.hpp"
#include "jobs/job_request.hpp"
#include "jobs/pipeline.hpp"
#include "jobs/service.hpp"
#include "jobs_test_support.hpp"

using namespace ballast::jobs;
using ballast::test::ServiceDir;
using ballast::test::wait_for;
using nlohmann::json;

namespace {

int run_ballast(const std::string& arguments, const std::string& log) {
  const int status = std::system((std::string(BALLAST_EXE) + " " + arguments + " > " + log + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// For the shell: JSON inside single quotes (the documents here hold none). Built with append: GCC 12
// warns, wrongly, on "'" + temporary (-Wrestrict).
std::string quoted(const json& value) {
  std::string text = "'";
  text.append(value.dump()).append("'");
  return text;
}

}  // namespace

// [loop-fixture]: CTest runs this case on its own as the setup of the "loop_job" fixture (tests/CMakeLists.txt):
// it leaves its finished database and data folder in BALLAST_FIXTURE_DIR for the web page's loop card.
TEST_CASE("a loop job through the queue gives the report of `ballast loop` on the same data, bit for bit",
          "[jobs][loop][e2e][loop-fixture]") {
  const std::filesystem::path fixtures(BALLAST_FIXTURE_DIR);
  // A failed run leaves no fixture behind, rather than last time's.
  std::filesystem::remove(fixtures / "loop_job.db");
  std::filesystem::remove_all(fixtures / "loop_job_data");
  ServiceDir dir("loop-job");
  json declared = ballast::test::job_data("tiny_repose.json");
  declared.erase("seed");
  declared.erase("threads");
  const std::string data_file = (dir.path / "data.json").string();
  const std::string log = (dir.path / "ballast.log").string();
  REQUIRE(run_ballast("synth --declared " + quoted(declared) + " --condition '{\"cylinder\":{\"lift_speed\":0.05}}'" +
                          " --condition '{\"cylinder\":{\"lift_speed\":0.1}}' --actual " +
                          quoted({{"floor", {{"static_friction", 0.25}}}}) +
                          " --replicates 3 --units mm --round 1 --out " + data_file,
                      log) == 0);
  const json data = read_json(data_file);
  const std::string knob = "/floor/static_friction=0.2:0.8";
  const json parameters = {{"restitution", 0.72}, {"static_friction", 0.56}, {"rolling_friction", 0.27}};

  auto service = std::make_unique<Service>(ServiceOptions{dir.db(), dir.data(), 2});
  service->start();
  const json request = {{"kind", "loop"}, {"data", data},        {"parameters", parameters}, {"seeds", 2},
                        {"catalogue", false}, {"knobs", {knob}}};
  const std::int64_t id = service->submit(normalise_request(request));
  REQUIRE(wait_for([&] { return is_final(service->store().job(id)->state); }, 600));
  const JobRow job = *service->store().job(id);
  INFO(job.error);
  REQUIRE(job.state == JobState::Succeeded);
  const json served = json::parse(job.result);
  std::map<std::string, int> stages;
  for (const RunRow& run : service->store().runs_of(id)) ++stages[run.stage];
  service.reset();  // closes the database, whose log is then checkpointed into the file the fixture copies

  const std::string report_file = (dir.path / "report.json").string();
  REQUIRE(run_ballast("loop " + data_file + " --seeds 2 --no-catalogue --knob " + knob + " --model " +
                          quoted({{"parameters", parameters}}) + " --jobs 2 --json " + report_file,
                      log) == 0);
  const json printed = read_json(report_file);

  // Every stage ran: 4 predictions (2 conditions x 2 seeds), 8 sensitivities, 4 runs with the effect added.
  CHECK(stages == std::map<std::string, int>{{"predictions", 4}, {"sensitivities", 8}, {"effect", 4}});
  CHECK(served.at("comparison").at("named") == "floor/static_friction");
  CHECK(served.at("cost").at("runs") == printed.at("cost").at("runs"));
  for (const char* part : {"conditions", "residuals", "tests", "beyond_noise", "notes", "comparison", "effect_added",
                           "seeds", "model"}) {
    INFO(part);
    CHECK(served.at(part) == printed.at(part));
  }
  CHECK(job.planned_runs == 16);
  std::filesystem::create_directories(fixtures);
  std::filesystem::copy_file(dir.db(), fixtures / "loop_job.db");
  std::filesystem::copy(dir.data(), fixtures / "loop_job_data", std::filesystem::copy_options::recursive);
}

TEST_CASE("a loop request is refused with the field named: its data set, its knobs, STL stones",
          "[jobs][loop]") {
  const json data = {{"units", "cm"},
                     {"tests", {{{"test", 1}, {"H", 10.0}, {"L", {20.0, 21.0, 19.0, 20.0}}},
                                {{"test", 2}, {"H", 11.0}, {"L", {20.0, 22.0, 19.0, 21.0}}}}}};
  CHECK_NOTHROW(normalise_request({{"kind", "loop"}, {"data", data}}));
  const auto refusal = [](const json& request) {
    try {
      normalise_request(request);
    } catch (const RequestError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  json bad = data;
  bad["tests"][1]["H"] = -1.0;
  CHECK_THAT(refusal({{"kind", "loop"}, {"data", bad}}), Catch::Contains("/data/tests/1/H"));
  CHECK_THAT(refusal({{"kind", "loop"}, {"data", data}, {"knobs", {"/floor/static_friction=0.9:0.1"}}}),
             Catch::Contains("/knobs/0"));
  // A knob whose configs the engine refuses (here a discrete patch with a lift speed below 0) is refused at
  // submission (Service::submit checks every config the sensitivities will run), before any run is made.
  const JobRequest patched = normalise_request(
      {{"kind", "loop"}, {"data", data}, {"knobs", {R"(backwards={"cylinder":{"lift_speed":-0.01}})"}}});
  CHECK_THROWS_WITH(check_loop_knobs(patched),
                    Catch::Contains("/knobs") && Catch::Contains("knob backwards at 1") &&
                        Catch::Contains("/cylinder/lift_speed"));
  json stone = data;
  stone["declared"] = {{"shape", {{"stl", "/etc/passwd"}, {"scale", 0.1}, {"spheres", 5}}}};
  CHECK_THAT(refusal({{"kind", "loop"}, {"data", stone}}), Catch::Contains("/data/declared/shape/stl") &&
                                                               Catch::Contains("absolute path"));
  // Lateral rounds: one that stops before the push's plateau stretch (the last fifth of its 10 mm) cannot be
  // read as the model's pushes are, and is refused at submission, before any run; a heap among rounds too.
  const json rounds = {{"units", "mm"},
                       {"force_units", "kN"},
                       {"tests",
                        {{{"kind", "lateral"}, {"displacement", {1.0, 2.0, 9.0, 10.0}}, {"force", {5, 7, 9, 9}}},
                         {{"kind", "lateral"}, {"displacement", {1.0, 2.0, 4.0}}, {"force", {5, 7, 8}}}}}};
  CHECK_THAT(refusal({{"kind", "loop"}, {"data", rounds}}),
             Catch::Contains("/data/tests/1/displacement") && Catch::Contains("plateau's stretch, 8-10 mm"));
  json mixed = rounds;
  mixed["tests"][1] = data["tests"][0];
  CHECK_THAT(refusal({{"kind", "loop"}, {"data", mixed}}),
             Catch::Contains("/data/tests/1/kind") && Catch::Contains("one kind"));
}

TEST_CASE("a loop job's data set names its STL stones in the server's DATA/stl", "[jobs][loop]") {
  ServiceDir dir("loop-stones");
  Service service({dir.db(), dir.data(), 0});
  service.start();
  json data = {{"units", "cm"},
               {"declared", {{"shape", {{"stl", "stone.stl"}, {"scale", 0.1}, {"spheres", 5}}}}},
               {"tests", {{{"test", 1}, {"H", 5.0}, {"L", {9.0, 10.0, 9.5, 10.5}}},
                          {{"test", 2}, {"H", 5.5}, {"L", {9.5, 10.0, 10.0, 10.5}}}}}};
  const json request = {{"kind", "loop"}, {"data", data}, {"catalogue", false}};
  try {
    service.submit(normalise_request(request));
    FAIL("a stone missing from DATA/stl was accepted");
  } catch (const RequestError& error) {
    CHECK(error.pointer() == "/data/declared/shape/stl");
    CHECK_THAT(error.what(), Catch::Contains("no file 'stone.stl'"));
  }
  std::filesystem::copy_file(std::string(BALLAST_TEST_DATA) + "/sleeper.stl", dir.path / "data" / "stl" / "stone.stl");
  const std::int64_t id = service.submit(normalise_request(request));
  const auto runs = service.store().runs_of(id);
  REQUIRE(runs.size() == 6);  // one condition, six seeds
  CHECK(json::parse(runs.front().input).at("shape").at("stl") == "stone.stl");
}

TEST_CASE("a loop takes its model from a finished calibration, its factors free to move", "[jobs][loop]") {
  ServiceDir dir("loop-calibration");
  Service service({dir.db(), dir.data(), 0});  // no workers: only what is stored is checked
  service.start();
  const JobRequest calibration = normalise_request(ballast::test::job_data("tiny_calibration.json"));
  const std::int64_t calibration_id = service.submit(calibration);
  const json data = {{"units", "cm"},
                     {"tests", {{{"test", 1}, {"H", 5.0}, {"L", {9.0, 10.0, 9.5, 10.5}}},
                                {{"test", 2}, {"H", 5.5}, {"L", {9.5, 10.0, 10.0, 10.5}}}}}};
  const json loop = {{"kind", "loop"}, {"data", data}, {"calibration_job", calibration_id},
                     {"free", {"/parameters/rolling_friction=0.05:0.25"}}};
  const auto refusal = [&](const json& request) {
    try {
      service.submit(normalise_request(request));
    } catch (const RequestError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  // Not before it has finished, not another kind, not one that does not exist, not beside a model.
  CHECK_THAT(refusal(loop), Catch::Contains("/calibration_job") && Catch::Contains("is queued"));
  json missing = loop;
  missing["calibration_job"] = 99;
  CHECK_THAT(refusal(missing), Catch::Contains("there is no job 99"));
  json both = loop;
  both["parameters"] = {{"restitution", 0.5}};
  CHECK_THAT(refusal(both), Catch::Contains("not both"));
  const std::int64_t repose_id = service.submit(normalise_request(ballast::test::job_data("tiny_repose_job.json")));
  json repose = loop;
  repose["calibration_job"] = repose_id;
  CHECK_THAT(refusal(repose), Catch::Contains("is a repose job, not a calibration"));

  const json optimum = {{"restitution", 0.61}, {"static_friction", 0.73}, {"rolling_friction", 0.12}};
  service.store().finish_job(calibration_id, JobState::Succeeded,
                             json{{"parameters", optimum}, {"optimum", {{"predicted_deg", 30.0}}}}.dump(), "");
  const std::int64_t id = service.submit(normalise_request(loop));
  const json stored = json::parse(service.store().job(id)->request);
  CHECK(stored.at("parameters") == optimum);
  CHECK(stored.at("repose") == calibration.repose);
  CHECK(stored.at("calibration").at("job") == calibration_id);
  CHECK_FALSE(stored.contains("calibration_job"));
  // The calibration's three factors move with every candidate, within its limits; the request's own free
  // rolling friction keeps its narrower range.
  CHECK(stored.at("free") == json({"/parameters/rolling_friction=0.05:0.25", "/parameters/restitution=0.4:0.8",
                                   "/parameters/static_friction=0.5:1.0"}));
  // The predictions run the calibrated model.
  const auto runs = service.store().runs_of(id);
  REQUIRE_FALSE(runs.empty());
  CHECK(json::parse(runs.front().input).at("parameters") == optimum);
  CHECK_FALSE(stored.contains("free_surface"));  // this calibration has no surface stored

  // With the calibration's fitted surface, angle = 30 + 10 A + 5 B^2 - 20 C + 4 A C in actual units, the
  // factors move along its solution set: its gradient at the optimum (0.61, 0.73, 0.12) is
  // (10 + 4 C, 10 B, -20 + 4 A) = (10.48, 7.3, -17.56).
  SurfaceRow surface;
  surface.job_id = calibration_id;
  surface.response = "angle_of_repose_deg";
  surface.coefficients = json{{"actual",
                               {{"1", {{"estimate", 30.0}}},
                                {"A", {{"estimate", 10.0}}},
                                {"B2", {{"estimate", 5.0}}},
                                {"C", {{"estimate", -20.0}}},
                                {"AC", {{"estimate", 4.0}}}}}}
                             .dump();
  for (std::string* part : {&surface.terms, &surface.anova, &surface.statistics, &surface.selection, &surface.optimum,
                            &surface.grid, &surface.data})
    *part = "{}";
  service.store().save_surface(surface);
  const json tied = json::parse(service.store().job(service.submit(normalise_request(loop)))->request);
  const json& gradient = tied.at("free_surface").at("gradient");
  CHECK(gradient.at("/parameters/restitution").get<double>() == Approx(10.48).epsilon(1e-12));
  CHECK(gradient.at("/parameters/static_friction").get<double>() == Approx(7.3).epsilon(1e-12));
  CHECK(gradient.at("/parameters/rolling_friction").get<double>() == Approx(-17.56).epsilon(1e-12));
  CHECK(tied.at("free_surface").at("at") == optimum);
}

TEST_CASE("a loop job on lateral rounds runs lateral tests and reads their stored curves", "[jobs][loop][lateral]") {
  // Two rounds of the tiny bed pushed 2 mm (made up for the test, in mm and N), the model's lateral fields,
  // one knob. The runs are not made here: each stage's results are written as a worker stores a lateral
  // run's (its curve), so that what is checked is the plumbing between the queue and loop/.
  json bed = ballast::test::job_data("tiny_lateral_job.json").at("lateral");
  bed.erase("seed");
  bed.erase("threads");
  const json data = {{"units", "mm"},
                     {"force_units", "N"},
                     {"declared", {{"push", bed.at("push")}}},
                     {"tests",
                      {{{"kind", "lateral"}, {"displacement", {0.5, 1.0, 1.5, 2.0}}, {"force", {40, 41, 42, 43}}},
                       {{"kind", "lateral"}, {"displacement", {0.5, 1.0, 1.5, 2.0}}, {"force", {42, 43, 44, 45}}}}}};
  json model = bed;
  model.erase("push");
  const json parameters = {{"restitution", 0.72}, {"static_friction", 0.56}, {"rolling_friction", 0.27}};
  const JobRequest r = normalise_request({{"kind", "loop"}, {"data", data}, {"lateral", model},
                                          {"parameters", parameters}, {"seeds", 2}, {"catalogue", false},
                                          {"knobs", {"/sleeper/static_friction=0.2:0.9:0.56"}}});
  // The model's curve: F = base + 20 (mu - 0.56) + seed + 2 d (d in mm), sampled every 0.1 mm to 2 mm.
  const auto curve_result = [](double base, double friction, std::int64_t seed) {
    json d = json::array(), f = json::array();
    for (int k = 1; k <= 20; ++k) {
      d.push_back(1e-4 * k);
      f.push_back(base + 20.0 * (friction - 0.56) + static_cast<double>(seed) + 2.0 * 0.1 * k);
    }
    return json{{"test", "lateral"}, {"curve", {{"displacement", d}, {"lateral_force", f}}}}.dump();
  };
  std::vector<RunRow> rows;
  std::vector<std::string> results;
  const auto add_stage = [&](const std::vector<RunPlan>& plans) {
    for (std::size_t k = 0; k < plans.size(); ++k) {
      const json input = json::parse(plans[k].input);
      REQUIRE(input.size() == 1);  // the envelope run_test reads as a lateral run
      const json& config = input.at("lateral");
      CHECK(config.at("parameters") == parameters);
      CHECK(config.at("sleeper").at("length") == 0.3);  // the model's bed
      RunRow row;
      row.stage = plans[k].stage;
      row.index = static_cast<std::int64_t>(k);
      row.state = RunState::Succeeded;
      row.point = plans[k].point;
      row.seed = plans[k].seed;
      rows.push_back(row);
      const double friction = config.at("sleeper").value("static_friction", 0.56);
      results.push_back(curve_result(40.0, friction, plans[k].seed));
    }
  };
  add_stage(loop_prediction_runs(r));
  REQUIRE(rows.size() == 2);
  const LoopStep sensitivities = advance_loop(r, "predictions", rows, results);
  CHECK(sensitivities.next_stage == "sensitivities");
  REQUIRE(sensitivities.runs.size() == 4);  // two more frictions, two seeds
  add_stage(sensitivities.runs);
  const LoopStep next = advance_loop(r, "sensitivities", rows, results);
  json report = next.report;
  if (next.next_stage == "effect") {
    add_stage(next.runs);
    report = advance_loop(r, "effect", rows, results).report;
  }
  REQUIRE(report.is_object());
  // The rounds read where the model's pushes are: a line over 1.5-2.5 mm (here 1.5-2 mm, the rounds' end)
  // at 2 mm, the mean over the push's last fifth (1.6-2 mm) for the plateau.
  const json& measured = report.at("conditions").at(0).at("measured");
  CHECK(measured.at("resistance_at_2mm_n") == json({43.0, 45.0}));
  CHECK(measured.at("plateau_n") == json({43.0, 45.0}));
  // The model's: 40 + seed + 2 d at 2 mm with seeds 1 and 2, and over 1.6-2 mm a mean d of 1.8 mm.
  const json& predicted = report.at("conditions").at(0).at("predicted");
  CHECK(predicted.at("resistance_at_2mm_n").at(0).get<double>() == Approx(45.0));
  CHECK(predicted.at("plateau_n").at(1).get<double>() == Approx(45.6));
  CHECK(report.at("residuals").at(0).at("observable") == "resistance_at_2mm_n");
  CHECK_THAT(report.at("comparison").at("method").get<std::string>(),
             Catch::Contains("the resistance at 2 mm and the plateau"));
}

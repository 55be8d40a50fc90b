// The loop on lateral rounds: a round and a simulated curve are read alike (the resistance at 2 mm as the
// lateral test reads it, the plateau over the push's last fifth), checked against a straight line whose
// readings are known in closed form and against the engine's own readings; a data set of rounds becomes
// conditions of the lateral observables; the model comparison works on that pair and names the knob whose
// sensitivity explains a residual.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/lateral_test.hpp"
#include "loop/candidates.hpp"
#include "loop/comparison.hpp"
#include "loop/observables.hpp"
#include "loop/predictions.hpp"
#include "loop/residuals.hpp"
#include "scene/measured_data.hpp"
#include "stats/errors.hpp"
#include "stats/random.hpp"

using namespace ballast;
using namespace ballast::loop;
using nlohmann::json;

namespace {

// Readings every 0.5 mm from 0.5 to `to_mm` of a force rising linearly: F = f0 + slope * d.
void linear_round(double to_mm, double f0, double slope_per_mm, std::vector<double>& d, std::vector<double>& f) {
  d.clear();
  f.clear();
  for (double mm = 0.5; mm <= to_mm + 1e-9; mm += 0.5) {
    d.push_back(mm * 1e-3);
    f.push_back(f0 + slope_per_mm * mm);
  }
}

json rounds_doc() {
  json tests = json::array();
  for (int k = 0; k < 3; ++k) {
    json d = json::array(), f = json::array();
    for (double mm = 0.5; mm <= 4.0 + 1e-9; mm += 0.5) {
      d.push_back(mm);
      f.push_back(30.0 + k + 2.0 * mm);
    }
    tests.push_back({{"kind", "lateral"}, {"displacement", d}, {"force", f}});
  }
  return {{"units", "mm"},
          {"force_units", "N"},
          {"declared",
           {{"sleeper", {{"length", 0.3}, {"base_width", 0.08}, {"top_width", 0.06}, {"height", 0.05}, {"mass", 3.0}}},
            {"bed", {{"sleepers", 1}, {"sleeper_spacing", 0.16}, {"depth_under_sleeper", 0.05},
                     {"shoulder_width", 0.05}, {"shoulder_height", 0.02}, {"ends", "periodic"}}},
            {"push", {{"speed", 0.002}, {"distance", 0.004}, {"readings", {0.001, 0.002, 0.004}}}},
            {"shape", "sphere"},
            {"grading", {{"sizes", {0.02, 0.025}}, {"mass_fractions", {0.5, 0.5}}, {"source", "a small bed"}}}}},
          {"tests", tests}};
}

}  // namespace

TEST_CASE("a round is read as the lateral test reads its curve: the line at 2 mm, the mean over the last fifth",
          "[loop][lateral]") {
  // F = 1000 + 500 d (d in mm), read every 0.5 mm to 10 mm. A straight line fitted over 1.5-2.5 mm gives
  // 1000 + 500 * 2 = 2000 N at 2 mm exactly; the plateau over the push's last fifth (8-10 mm of a 10 mm
  // push) is the mean of 1000 + 500 d at d = 8, 8.5, ..., 10, that is 1000 + 500 * 9 = 5500 N.
  std::vector<double> d, f;
  linear_round(10.0, 1000.0, 500.0, d, f);
  engine::PushSpec push;  // the schema's: 10 mm, a 1 mm window, the last 0.2
  const Observations o = observe_push_curve(d, f, push);
  CHECK(o[kResistanceAt2mm] == Approx(2000.0).epsilon(1e-12));
  CHECK(o[kPlateau] == Approx(5500.0).epsilon(1e-12));
  // A round that goes beyond the push is averaged over the push's stretch only (8-10 mm, not 9.6-12).
  linear_round(12.0, 1000.0, 500.0, d, f);
  CHECK(observe_push_curve(d, f, push)[kPlateau] == Approx(5500.0).epsilon(1e-12));
  // A round that stops short of either stretch cannot be read there, and says where it was looked for.
  linear_round(7.5, 1000.0, 500.0, d, f);
  CHECK_THROWS_WITH(observe_push_curve(d, f, push), Catch::Contains("plateau's stretch, 8-10 mm"));
  const std::vector<double> late = {0.004, 0.006, 0.009}, forces = {1.0, 2.0, 3.0};
  CHECK_THROWS_WITH(observe_push_curve(late, forces, push), Catch::Contains("at 2 mm"));
}

TEST_CASE("a simulated curve is read at 2 mm as the engine reads it", "[loop][lateral]") {
  // A noisy curve sampled every 0.1 mm to the push's end: the loop's reading at 2 mm is the engine's own
  // (lateral_readings), and its plateau the engine's when the curve ends at the push's distance.
  stats::RandomStream noise(5);
  engine::PushSpec push;
  push.distance = 0.004;
  std::vector<engine::LateralSample> curve;
  std::vector<double> d, f;
  for (int k = 1; k <= 40; ++k) {
    engine::LateralSample s;
    s.displacement = 1e-4 * k;
    s.lateral_force = 35.0 * (1.0 - std::exp(-s.displacement / 3e-4)) + noise.normal();
    curve.push_back(s);
    d.push_back(s.displacement);
    f.push_back(s.lateral_force);
  }
  const Observations o = observe_push_curve(d, f, push);
  const std::vector<engine::LateralReading> engine_readings = engine::lateral_readings(curve, push);
  CHECK(engine_readings.at(1).displacement == 0.002);
  CHECK(o[kResistanceAt2mm] == Approx(engine_readings.at(1).force).epsilon(1e-12));
  double from = 0.0;
  CHECK(o[kPlateau] == Approx(engine::lateral_plateau(curve, push, from)).epsilon(1e-12));
}

TEST_CASE("a data set of rounds becomes conditions of the lateral observables", "[loop][lateral]") {
  const scene::MeasuredDataSet data = scene::parse_measured_data(rounds_doc(), ".");
  CHECK(&observables_of(data) == &lateral_observables());
  // Two model seeds of a push, F = 27.5 + seed + 2 d (d in mm), sampled every 0.1 mm: 31.5 and 32.5 N at
  // 2 mm against the rounds' 34, 35 and 36 N, a residual of 3 N; on the plateau the samples from 3.2 to
  // 4 mm average d = 3.6 mm (34.7 and 35.7 N) against the rounds' 37.5, 38.5 and 39.5 N, a residual of 3.3 N.
  std::vector<PredictedTest> predicted;
  for (int seed = 0; seed < 2; ++seed) {
    std::vector<double> d, f;
    for (int k = 1; k <= 40; ++k) {
      d.push_back(1e-4 * k);
      f.push_back(27.5 + seed + 2.0 * d.back() * 1000.0);
    }
    predicted.push_back(predicted_push(0, data, d, f));
  }
  const LoopInput input = loop_input(data, predicted);
  CHECK(input.observables.test == "lateral");
  REQUIRE(input.conditions.size() == 1);
  REQUIRE(input.conditions[0].measured.size() == 3);
  // Round 1 (k = 0): F = 30 + 2 d, so 34 N at 2 mm; its plateau over 3.2-4 mm is the mean at 3.5 and 4 mm.
  CHECK(input.conditions[0].measured[0][kResistanceAt2mm] == Approx(34.0));
  CHECK(input.conditions[0].measured[0][kPlateau] == Approx(30.0 + 2.0 * 3.75));
  const ResidualReport report = analyse_residuals(input.conditions, 0.05, 0.8, input.observables);
  REQUIRE(report.residuals.size() == 2);
  CHECK(report.residuals[0].residual == Approx(3.0).margin(1e-9));
  CHECK(report.residuals[1].residual == Approx(3.3).margin(1e-9));

  // A round that stops before the plateau's stretch is refused at its field.
  json short_round = rounds_doc();
  short_round["tests"][1]["displacement"] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  short_round["tests"][1]["force"] = {31.0, 32.0, 33.0, 34.0, 35.0, 36.0};
  const scene::MeasuredDataSet shorter = scene::parse_measured_data(short_round, ".");
  CHECK_THROWS_WITH(loop_input(shorter, predicted),
                    Catch::Contains("/tests/1/displacement") && Catch::Contains("plateau's stretch"));
}

TEST_CASE("the comparison on lateral rounds names the knob whose sensitivity explains the residual",
          "[loop][lateral]") {
  // Two beds; the model's resistance at 2 mm rises 30 N and its plateau 36 N per unit of sleeper friction,
  // and a second knob moves nothing. The rounds are the model's at a friction of 0.8 (declared 0.56), with
  // 1.5 N of scatter; the comparison's likelihood is that of the lateral pair, not of a heap's H and L.
  stats::RandomStream noise(17);
  const std::vector<Knob> catalogue = lateral_catalogue();
  REQUIRE(catalogue.size() == 3);
  const Knob sleeper = catalogue[0];
  CHECK(declared_value(sleeper, {{"parameters", {{"static_friction", 0.6}}}}) == 0.6);  // the ballast's
  CHECK(declared_value(sleeper, json::object()) == 0.56);
  // A data set of rounds pushed at a constant speed adds the jack's loading, sized from its rounds.
  const std::vector<Knob> for_rounds = catalogue_of(scene::parse_measured_data(rounds_doc(), "."));
  REQUIRE(for_rounds.size() == 4);
  CHECK(for_rounds[3].name == "jack loading");
  CHECK(for_rounds[3].discrete());
  Knob idle{"idle knob", "/idle", false, 0.5, "", 0.0, 1.0, ""};
  SensitivityPlan plan;
  plan.knobs = {sleeper, idle};
  plan.levels = {knob_levels(sleeper, 0.56), knob_levels(idle, 0.5)};
  plan.declared_level = {1, 1};
  auto model = [&](double base, double friction) {
    std::vector<Observations> pushes;
    for (int k = 0; k < 5; ++k)
      pushes.push_back(observe_push(base + 30.0 * friction + 1.5 * noise.normal(),
                                    base + 5.0 + 36.0 * friction + 1.5 * noise.normal()));
    return pushes;
  };
  std::vector<ConditionData> conditions;
  std::vector<std::vector<std::array<std::vector<Observations>, 3>>> predicted(
      2, std::vector<std::array<std::vector<Observations>, 3>>(2));
  for (double base : {10.0, 20.0}) {
    ConditionData c;
    c.name = "bed " + std::to_string(base);
    c.measured = model(base, 0.8);
    c.predicted = model(base, 0.56);
    const std::size_t index = conditions.size();
    predicted[0][index][0] = model(base, plan.levels[0][0]);
    predicted[0][index][2] = model(base, plan.levels[0][2]);
    predicted[1][index][0] = model(base, 0.56);
    predicted[1][index][2] = model(base, 0.56);
    conditions.push_back(c);
  }
  const Comparison r = compare_candidates(conditions, plan, predicted, 0.05, 0.8, lateral_observables());
  REQUIRE(r.named);
  CHECK(*r.named == 0);
  CHECK(r.candidates[0].best == Approx(0.8).margin(0.08));
  CHECK(r.candidates[0].interval_low <= 0.8);
  CHECK(r.candidates[0].interval_high >= 0.8);
  CHECK_THAT(r.verdict, Catch::Contains("sleeper friction"));
  CHECK_THAT(comparison_json(r).at("method").get<std::string>(),
             Catch::Contains("the resistance at 2 mm and the plateau"));
}

// Measured lateral rounds beside a simulated curve: the figures against hand-computed ones for straight
// lines, where the interpolation is exact.
#include "loop/lateral_rounds.hpp"

#include <catch2/catch.hpp>

using namespace ballast;
using nlohmann::json;

namespace {

// A simulated curve F = 1 kN + 0.5 kN/mm from 0.1 to 4 mm, its readings as the test takes them.
engine::LateralResult straight_curve() {
  engine::LateralResult r;
  for (int k = 1; k <= 40; ++k) {
    engine::LateralSample s;
    s.displacement = 1e-4 * k;
    s.lateral_force = 1000.0 + 5e5 * s.displacement;
    r.curve.push_back(s);
  }
  engine::PushSpec push;
  push.distance = 0.004;
  push.readings = {0.001, 0.002, 0.004};
  r.readings = engine::lateral_readings(r.curve, push);
  return r;
}

scene::MeasuredRound round(int label, std::vector<double> displacement, std::vector<double> force) {
  scene::MeasuredRound m;
  m.label = label;
  m.displacement_m = std::move(displacement);
  m.force_n = std::move(force);
  m.config = json::object();
  return m;
}

}  // namespace

TEST_CASE("a round is compared over the displacements the curve covers", "[loop][lateral]") {
  const engine::LateralResult r = straight_curve();
  scene::MeasuredRounds rounds;
  // Round 1: 100 N above the line at 0.5, 1.5, 2.5 and 3.5 mm, then 6 mm, beyond the curve.
  rounds.rounds.push_back(round(1, {0.0005, 0.0015, 0.0025, 0.0035, 0.006}, {1350, 1850, 2350, 2850, 4000}));
  // Round 2: 0 and 2 mm only, the first before the curve's first sample (0.1 mm).
  rounds.rounds.push_back(round(2, {0.0, 0.002}, {0.0, 1800.0}));
  rounds.rounds[1].config = {{"push", {{"speed", 0.002}}}, {"seed", 1}};
  const json run_config = {{"push", {{"speed", 0.001}}}};
  const std::vector<loop::RoundComparison> c = loop::compare_rounds(r, rounds, run_config);
  REQUIRE(c.size() == 2);
  CHECK(c[0].points == 4);
  CHECK(c[0].from_m == Approx(0.0005));
  CHECK(c[0].to_m == Approx(0.0035));
  REQUIRE(c[0].rmse_n);
  CHECK(*c[0].rmse_n == Approx(100.0).epsilon(1e-9));
  // At 2 mm: the round interpolated between 1.5 and 2.5 mm (2100 N); the simulation's fitted reading (2000 N).
  REQUIRE(c[0].measured_at_2mm_n);
  CHECK(*c[0].measured_at_2mm_n == Approx(2100.0).epsilon(1e-12));
  REQUIRE(c[0].simulated_at_2mm_n);
  CHECK(*c[0].simulated_at_2mm_n == Approx(2000.0).epsilon(1e-9));
  CHECK(c[0].differing_fields.empty());

  CHECK(c[1].points == 1);  // only the 2 mm reading lies within the curve
  CHECK(*c[1].rmse_n == Approx(200.0).epsilon(1e-9));
  CHECK(*c[1].measured_at_2mm_n == Approx(1800.0));
  // It declares a push at 2 mm/s where the run pushed at 1; the seed the run leaves out is not counted.
  REQUIRE(c[1].differing_fields.size() == 1);
  CHECK(c[1].differing_fields[0] == "/push/speed");

  const json block = loop::rounds_json(rounds, c);
  CHECK(block.at("rounds").size() == 2);
  CHECK(block.at("rounds")[0].at("resistance_at_2mm").at("difference").get<double>() == Approx(-100.0));
}

TEST_CASE("a round wholly outside the curve has no figures, and says so", "[loop][lateral]") {
  const engine::LateralResult r = straight_curve();
  scene::MeasuredRounds rounds;
  rounds.rounds.push_back(round(7, {0.005, 0.008}, {3000, 3100}));
  const std::vector<loop::RoundComparison> c = loop::compare_rounds(r, rounds, json::object());
  CHECK(c[0].points == 0);
  CHECK_FALSE(c[0].rmse_n);
  CHECK_FALSE(c[0].measured_at_2mm_n);
  const json block = loop::rounds_json(rounds, c);
  CHECK(block.at("rounds")[0].at("rmse").is_null());
}

TEST_CASE("the curve is interpolated between samples and not beyond them", "[loop][lateral]") {
  const engine::LateralResult r = straight_curve();
  CHECK(*loop::curve_force_at(r.curve, 0.00015) == Approx(1075.0).epsilon(1e-12));
  CHECK(*loop::curve_force_at(r.curve, 0.004) == Approx(3000.0).epsilon(1e-12));
  CHECK_FALSE(loop::curve_force_at(r.curve, 0.00005));
  CHECK_FALSE(loop::curve_force_at(r.curve, 0.0041));
  CHECK_FALSE(loop::curve_force_at({}, 0.001));
}

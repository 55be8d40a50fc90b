// A discrete candidate (a protocol other than the declared one, such as a jack's load steps where a constant
// push speed is declared): its patch applied whole, its runs seeded apart from the predictions, the jack's
// steps sized from the rounds, and the comparison's one-sided test of its effect's weight on constructed
// data, where the weight that made the data is known.
#include <catch2/catch.hpp>

#include "loop/candidates.hpp"
#include "loop/comparison.hpp"
#include "scene/lateral_config.hpp"
#include "stats/errors.hpp"
#include "stats/random.hpp"

using namespace ballast;
using namespace ballast::loop;
using nlohmann::json;

TEST_CASE("a discrete knob applies its patch whole, or nothing", "[loop]") {
  const Knob jack = parse_knob(R"(jack={"push":{"control":"force","load_steps":[10,20],"step_hold":0.5}})");
  CHECK(jack.discrete());
  CHECK(jack.name == "jack");
  const json config = {{"push", {{"speed", 0.02}, {"distance", 0.004}}}, {"seed", 3}};
  CHECK(declared_value(jack, config) == 0.0);
  CHECK(with_knob(config, jack, 0.0) == config);
  const json jacked = with_knob(config, jack, 1.0);
  CHECK(jacked.at("push").at("control") == "force");
  CHECK(jacked.at("push").at("load_steps") == json::array({10, 20}));
  CHECK(jacked.at("push").at("distance") == 0.004);  // a merge patch keeps what it does not name
  CHECK_THROWS_WITH(with_knob(config, jack, 0.5), Catch::Contains("taken whole"));
  CHECK_THROWS_WITH(parse_knob("jack={oops"), Catch::Contains("not JSON"));
  CHECK_THROWS_WITH(parse_knob("jack={}"), Catch::Contains("JSON object"));
  CHECK(knob_levels(jack, 0.0) == std::array<double, 3>{0.0, 0.0, 1.0});
}

TEST_CASE("the jack's steps are sized from the rounds' plateau and the declared push's duration", "[loop]") {
  // Plateaus of 40 and 48 N: steps of 44 / 8 = 5.5 N up to 3 x 44 = 132 N (24 steps). Pushes of 4 mm at 5
  // and 20 mm/s last 0.8 and 0.2 s: each step is held 0.5 / 8 = 0.0625 s.
  const json readings = {0.001, 0.002, 0.004};
  const std::vector<json> configs = {{{"push", {{"speed", 0.005}, {"distance", 0.004}, {"readings", readings}}}},
                                     {{"push", {{"speed", 0.02}, {"distance", 0.004}, {"readings", readings}}}}};
  const std::optional<Knob> jack = jack_loading_knob({40.0, 48.0}, configs);
  REQUIRE(jack);
  const json& push = jack->alternative.at("push");
  CHECK(push.at("control") == "force");
  REQUIRE(push.at("load_steps").size() == 24);
  CHECK(push.at("load_steps").front().get<double>() == Approx(5.5));
  CHECK(push.at("load_steps").back().get<double>() == Approx(132.0));
  CHECK(push.at("step_hold").get<double>() == Approx(0.0625));
  // The jacked config is one the lateral test reads: force control, the steps, the hold.
  const scene::LateralConfig jacked_config = scene::parse_lateral_config(with_knob(configs[0], *jack, 1.0), ".");
  CHECK(jacked_config.test.push.control == engine::PushControl::Force);
  CHECK(jacked_config.test.push.load_steps.size() == 24);
  CHECK(jacked_config.test.push.step_hold == Approx(0.0625));
  CHECK(jacked_config.test.push.distance == 0.004);
  // Rounds that declare force control already declare their protocol: no candidate.
  std::vector<json> jacked = configs;
  jacked[1]["push"]["control"] = "force";
  CHECK_FALSE(jack_loading_knob({40.0, 48.0}, jacked));
  CHECK_FALSE(jack_loading_knob({}, configs));
}

TEST_CASE("a discrete knob's runs share fresh seeds, apart from the predictions'", "[loop]") {
  const Knob jack = parse_knob(R"(jack={"push":{"control":"force","load_rate":100}})");
  std::vector<PredictionRun> predictions;
  for (std::uint64_t seed : {1, 2}) predictions.push_back({0, seed, {{"seed", seed}, {"push", {{"speed", 0.02}}}}});
  const SensitivityPlan plan = plan_sensitivities(predictions, {jack});
  REQUIRE(plan.runs.size() == 4);
  CHECK(plan.declared_level[0] == 1);
  for (const SensitivityRun& run : plan.runs) {
    CHECK(run.level != 1);
    CHECK(run.seed > kAlternativeSeedOffset);
    CHECK(run.config.at("seed") == run.seed);
    CHECK(run.config.at("push").contains("control") == (run.level == 2));
  }
  CHECK(plan.runs[0].seed == plan.runs[2].seed);  // the declared protocol and the alternative, paired
}

namespace {

// Two conditions of pushes (N at 2 mm, N on the plateau) with a seed scatter of 1 N. The alternative lowers
// the 2 mm reading by 4 N and raises the plateau by 1 N; the rounds are the model's with `weight` of that
// effect, plus noise.
struct Constructed {
  std::vector<ConditionData> conditions;
  SensitivityPlan plan;
  std::vector<std::vector<std::array<std::vector<Observations>, 3>>> predicted;
};

Constructed constructed(double weight, stats::RandomStream& noise, double size = 1.0) {
  Constructed c;
  const Knob jack = parse_knob(R"(jack={"push":{"control":"force","load_rate":100}})");
  c.plan.knobs = {jack};
  c.plan.levels = {knob_levels(jack, 0.0)};
  c.plan.declared_level = {1};
  auto pushes = [&](double base, double w) {
    std::vector<Observations> out;
    for (int k = 0; k < 4; ++k)
      out.push_back(observe_push(base - 4.0 * size * w + noise.normal(), base + 2.0 + size * w + noise.normal()));
    return out;
  };
  c.predicted.assign(1, std::vector<std::array<std::vector<Observations>, 3>>(2));
  for (double base : {40.0, 50.0}) {
    ConditionData d;
    d.name = std::to_string(base);
    d.measured = pushes(base, weight);
    d.predicted = pushes(base, 0.0);
    c.predicted[0][c.conditions.size()][0] = pushes(base, 0.0);
    c.predicted[0][c.conditions.size()][2] = pushes(base, 1.0);
    c.conditions.push_back(d);
  }
  return c;
}

Comparison compare(const Constructed& c) {
  return compare_candidates(c.conditions, c.plan, c.predicted, 0.05, 0.8, lateral_observables());
}

}  // namespace

TEST_CASE("the comparison names a discrete alternative that made the data, and its weight", "[loop]") {
  stats::RandomStream noise(17);
  const Comparison r = compare(constructed(1.0, noise));
  INFO(comparison_json(r).dump(1));
  REQUIRE(r.named);
  const CandidateResult& jack = r.candidates[0];
  CHECK(jack.at_boundary);
  CHECK(jack.best == Approx(1.0).margin(0.25));
  CHECK(jack.interval_low > 0.0);
  CHECK(effect_value(jack) == 1.0);  // added whole, whatever its fitted weight
  CHECK_THAT(r.verdict, Catch::Contains("jack") && Catch::Contains("weight"));
  CHECK(comparison_json(r).at("candidates").at(0).at("added") == 1.0);
}

TEST_CASE("a discrete alternative is tested one-sided and at its level under the null", "[loop]") {
  // The opposite of the alternative's effect is not the alternative: never named.
  stats::RandomStream opposite(19);
  CHECK_FALSE(compare(constructed(-1.0, opposite)).named);
  // Under the null the score test fires about alpha of the time (binomial sd of 300 draws at 5% is 1.3%);
  // what it fires on is a part of the alternative, never the whole of it, so nothing is named.
  stats::RandomStream noise(23);
  int fired = 0, named = 0;
  for (int k = 0; k < 300; ++k) {
    const Comparison r = compare(constructed(0.0, noise));
    fired += r.candidates[0].p_holm < 0.05;
    named += r.named.has_value();
  }
  INFO("under the null the score fired " << fired << " and named " << named << " of 300");
  CHECK(fired < 27);  // 11 of 300 (3.7%) with these seeds
  CHECK(fired > 3);   // a one-sided test at 5% that never fires would not be at its level either
  CHECK(named <= fired);
}

TEST_CASE("a discrete alternative that the data hold only in part is not named", "[loop]") {
  // An alternative five times as strong as what made the data (its weight 0.2): the score test sees the
  // direction, but the alternative whole would overshoot, so it is not added.
  stats::RandomStream noise(29);
  const Comparison r = compare(constructed(0.2, noise, 5.0));
  INFO(comparison_json(r).dump(1));
  CHECK_FALSE(r.named);
  const CandidateResult& jack = r.candidates[0];
  CHECK(jack.p_holm < 1e-4);
  CHECK(jack.best == Approx(0.2).margin(0.08));
  CHECK(jack.interval_high < 1.0);
  REQUIRE(r.notes.size() == 1);
  CHECK_THAT(r.notes[0], Catch::Contains("stops short of the alternative whole"));
}

TEST_CASE("the model's own candidates: the stones' shape, the rolling lever, the stiffness", "[loop]") {
  const std::vector<Knob> spheres = model_catalogue({{"shape", "sphere"}});
  REQUIRE(spheres.size() == 3);
  CHECK(spheres[0].alternative == json{{"shape", "ballast_blocky"}});
  CHECK(spheres[1].alternative.at("parameters").at("rolling_lever") == "effective");
  CHECK(spheres[2].scale);
  CHECK(with_knob({{"youngs_modulus", 1e9}}, spheres[2], 2.0).at("youngs_modulus") == 2e9);
  CHECK(with_knob(json::object(), spheres[2], 0.5).at("youngs_modulus") == Approx(2.725e8));
  // A model of clumps (the schemas' default shape) with LIGGGHTS's lever: no shape candidate, the other lever.
  const std::vector<Knob> clumps = model_catalogue({{"parameters", {{"rolling_lever", "effective"}}}});
  REQUIRE(clumps.size() == 2);
  CHECK(clumps[0].name == "rolling lever: contact");
}

// The catalogue's knobs and the model comparison on constructed sensitivities: a knob whose sensitivity
// explains the residual is named at the value that explains it; under the null the comparison names a knob
// at most alpha of the time (simulation); a knob that moves nothing is never named and could not be.
#include "loop/candidates.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "loop/comparison.hpp"
#include "stats/errors.hpp"
#include "stats/random.hpp"

using namespace ballast;
using namespace ballast::loop;
using nlohmann::json;

TEST_CASE("knobs read, set and scale config fields", "[loop]") {
  const Knob tube = parse_knob("/cylinder/static_friction=0:0.6:0");
  CHECK(tube.pointer == "/cylinder/static_friction");
  CHECK(tube.low == 0.0);
  CHECK(tube.high == 0.6);
  CHECK(tube.declared == 0.0);
  const Knob lift = parse_knob("/cylinder/lift_speed*=0.5:2");
  CHECK(lift.scale);
  CHECK_THROWS_AS(parse_knob("cylinder/x=0:1"), stats::InputError);
  CHECK_THROWS_AS(parse_knob("/x=1:0"), stats::InputError);
  CHECK_THROWS_AS(parse_knob("/x=a:1"), stats::InputError);

  const json config = {{"cylinder", {{"lift_speed", 0.04}}}, {"parameters", {{"restitution", 0.6}}}};
  CHECK(with_knob(config, lift, 1.5).at("cylinder").at("lift_speed") == Approx(0.06));
  CHECK(with_knob(config, tube, 0.3).at("cylinder").at("static_friction") == 0.3);
  CHECK(with_knob(config, tube, 0.3).at("cylinder").at("lift_speed") == 0.04);
  const std::vector<Knob> catalogue = repose_catalogue();
  REQUIRE(catalogue.size() == 4);
  // Declared values: given, or the schema's default, or (the floor's restitution) the ballast's.
  CHECK(declared_value(catalogue[0], config) == 0.52);
  CHECK(declared_value(catalogue[2], config) == 0.6);
  CHECK(declared_value(catalogue[3], config) == 1.0);

  CHECK(knob_levels(catalogue[0], 0.52) == std::array<double, 3>{0.15, 0.52, 0.9});
  CHECK(knob_levels(catalogue[1], 0.0) == std::array<double, 3>{0.0, 0.3, 0.6});
  CHECK_THROWS_WITH(knob_levels(catalogue[0], 1.2), Catch::Contains("outside its range"));
}

namespace {

Observations heap(double h, double l) { return observe_heap(h, {l, l, l, l}); }

// Two conditions; the model's H falls by 0.02 m per unit of knob A (and L rises 0.01), knob B moves nothing.
// The lab's heaps are the model's at knob A = `truth` (its declared value is 0.5), plus noise.
struct Constructed {
  std::vector<ConditionData> conditions;
  SensitivityPlan plan;
  std::vector<std::vector<std::array<std::vector<Observations>, 3>>> predicted;
};

Constructed constructed(double truth, stats::RandomStream& noise) {
  const double sd = 0.002;
  Constructed c;
  Knob a{"knob A", "/a", false, 0.5, "", 0.0, 1.0, ""}, b{"knob B", "/b", false, 0.5, "", 0.0, 1.0, ""};
  c.plan.knobs = {a, b};
  c.plan.levels = {knob_levels(a, 0.5), knob_levels(b, 0.5)};
  c.plan.declared_level = {1, 1};
  auto model = [&](double base, double knob_a) {
    std::vector<Observations> heaps;
    for (int k = 0; k < 5; ++k)
      heaps.push_back(
          heap(base - 0.02 * knob_a + sd * noise.normal(), 0.1 + 0.01 * knob_a + sd * noise.normal()));
    return heaps;
  };
  c.predicted.assign(2, std::vector<std::array<std::vector<Observations>, 3>>(2));
  for (double base : {0.06, 0.05}) {
    ConditionData d;
    d.name = std::to_string(base);
    d.measured = model(base, truth);
    d.predicted = model(base, 0.5);
    const std::size_t index = c.conditions.size();
    c.predicted[0][index][0] = model(base, 0.0);
    c.predicted[0][index][2] = model(base, 1.0);
    c.predicted[1][index][0] = model(base, 0.5);
    c.predicted[1][index][2] = model(base, 0.5);
    c.conditions.push_back(d);
  }
  return c;
}

}  // namespace

TEST_CASE("the comparison names the knob that explains the residual, at the value that does", "[loop]") {
  stats::RandomStream noise(7);
  const Constructed c = constructed(0.2, noise);
  const Comparison r = compare_candidates(c.conditions, c.plan, c.predicted);
  REQUIRE(r.named);
  CHECK(*r.named == 0);
  const CandidateResult& a = r.candidates[0];
  CHECK(a.best == Approx(0.2).margin(0.06));
  CHECK(a.interval_low <= 0.2);
  CHECK(a.interval_high >= 0.2);
  CHECK(a.held_out_after < 0.5 * a.held_out_before);
  // Knob B's sensitivity is noise; its score may still point along the large residual, but within its range
  // it cannot reach it: not named, and far from A's fit.
  CHECK(r.indistinguishable.empty());
  CHECK(r.candidates[1].chi2_best > r.candidates[0].chi2_best + 10.0);
  CHECK_THAT(r.verdict, Catch::Contains("knob A"));
}

TEST_CASE("under the null the comparison names a knob at most alpha of the time", "[loop]") {
  stats::RandomStream noise(11);
  int named = 0;
  for (int k = 0; k < 300; ++k)
    named += compare_candidates(constructed(0.5, noise).conditions, constructed(0.5, noise).plan,
                                constructed(0.5, noise).predicted)
                 .named.has_value();
  // The data sets above mix three independent draws (lab, plan and sensitivities): still the null.
  // Binomial sd of 300 draws at 5% is 1.3%: 9% is beyond chance.
  INFO("named under the null: " << named << " of 300");
  CHECK(named < 27);  // 12 of 300 (4%) with these seeds
  // A knob that moves nothing: its detectable change is far beyond its range.
  stats::RandomStream again(3);
  const Constructed c = constructed(0.5, again);
  const Comparison r = compare_candidates(c.conditions, c.plan, c.predicted);
  CHECK(r.candidates[1].detectable_change > 1.0);
  CHECK(r.candidates[0].detectable_change < 0.3);
  CHECK_THAT(r.verdict, Catch::Contains("no missing effect"));
}

TEST_CASE("a bias along a free parameter's sensitivity is not taken for a missing effect", "[loop]") {
  // The lab's heaps are 0.006 m higher than the model's, as a calibrated parameter 0.3 units off would make
  // them (its sensitivity: H +0.02 per unit, L unchanged); knob A moves H -0.02 and L +0.01 per unit. With
  // the parameter fixed, knob A takes the bias for itself; with it free, A's own direction (L) shows nothing.
  stats::RandomStream noise(5);
  Constructed c = constructed(0.5, noise);
  for (ConditionData& d : c.conditions) {
    for (Observations& h : d.measured) h.value[kHeight] += 0.006;
  }
  const Comparison fixed = compare_candidates(c.conditions, c.plan, c.predicted);
  REQUIRE(fixed.named);
  CHECK(*fixed.named == 0);

  // Knob B becomes the free parameter: its runs now carry the H sensitivity.
  Constructed f = c;
  f.plan.knobs[1].free = true;
  for (std::size_t index = 0; index < 2; ++index) {
    for (std::size_t level : {std::size_t{0}, std::size_t{2}}) {
      for (Observations& h : f.predicted[1][index][level])
        h.value[kHeight] += 0.02 * (f.plan.levels[1][level] - 0.5);
    }
  }
  const Comparison free = compare_candidates(f.conditions, f.plan, f.predicted);
  REQUIRE(free.candidates.size() == 1);
  REQUIRE(free.free.size() == 1);
  INFO(comparison_json(free).dump(1));
  CHECK_FALSE(free.named);
  REQUIRE(free.candidates[0].free_shift.size() == 1);
  CHECK(free.candidates[0].free_shift[0] == Approx(0.3).margin(0.1));  // the parameter's offset, recovered
}

namespace {

// `c` with knob B free and carrying an H sensitivity of +0.02 per unit, and knob C a copy of it.
Constructed with_two_free(Constructed c) {
  c.plan.knobs[1].free = true;
  c.plan.knobs.push_back(c.plan.knobs[1]);
  c.plan.knobs[2].name = "knob C";
  c.plan.knobs[2].pointer = "/c";
  c.plan.levels.push_back(c.plan.levels[1]);
  c.plan.declared_level.push_back(1);
  for (std::size_t index = 0; index < 2; ++index) {
    for (std::size_t level : {std::size_t{0}, std::size_t{2}}) {
      for (Observations& h : c.predicted[1][index][level])
        h.value[kHeight] += 0.02 * (c.plan.levels[1][level] - 0.5);
    }
  }
  c.predicted.push_back(c.predicted[1]);
  return c;
}

}  // namespace

TEST_CASE("free parameters tied by a calibration's surface move only along its solution set", "[loop]") {
  // As above, with two free parameters (B and C) of the same H sensitivity, +0.02 per unit: the lab's 0.006 m
  // bias is 0.3 units of either. A surface gradient (1, 1) at the optimum lets them move only as C = -B, which
  // moves H not at all, so knob A takes the bias as when nothing is free; a gradient (1, 0) freezes B and lets
  // C absorb the bias. Either way the fitted shift is orthogonal to the gradient.
  stats::RandomStream noise(5);
  Constructed c = with_two_free(constructed(0.5, noise));
  for (ConditionData& d : c.conditions) {
    for (Observations& h : d.measured) h.value[kHeight] += 0.006;
  }

  const auto tied = [&](double gb, double gc) {
    Constructed t = c;
    t.plan.knobs[1].surface_gradient = gb;
    t.plan.knobs[2].surface_gradient = gc;
    return compare_candidates(t.conditions, t.plan, t.predicted);
  };
  const Comparison along = tied(1.0, 1.0);
  INFO(comparison_json(along).dump(1));
  CHECK(along.free_on_surface);
  REQUIRE(along.named);
  CHECK(*along.named == 0);
  const std::vector<double>& s = along.candidates[0].free_shift;
  REQUIRE(s.size() == 2);
  CHECK(std::abs(s[0] + s[1]) < 1e-12);
  CHECK(comparison_json(along).at("free_moves").get<std::string>().find("solution set") != std::string::npos);

  const Comparison c_only = tied(1.0, 0.0);
  CHECK_FALSE(c_only.named);
  REQUIRE(c_only.candidates[0].free_shift.size() == 2);
  CHECK(std::abs(c_only.candidates[0].free_shift[0]) < 1e-12);
  CHECK(c_only.candidates[0].free_shift[1] == Approx(0.3).margin(0.1));

  // Without gradients both move freely and absorb the bias between them.
  const Comparison untied = compare_candidates(c.conditions, c.plan, c.predicted);
  CHECK_FALSE(untied.free_on_surface);
  CHECK_FALSE(untied.named);
}

TEST_CASE("under the null, free parameters tied by a surface leave the comparison at its level", "[loop]") {
  // The same 300 constructed null data sets as above, with two free parameters tied by a gradient (1, 2):
  // the score test, with one free direction projected out and one degree of freedom less, still names a
  // knob at most about alpha of the time.
  stats::RandomStream noise(11);
  int named = 0;
  for (int k = 0; k < 300; ++k) {
    Constructed c = with_two_free(constructed(0.5, noise));
    c.plan.knobs[1].surface_gradient = 1.0;
    c.plan.knobs[2].surface_gradient = 2.0;
    named += compare_candidates(c.conditions, c.plan, c.predicted).named.has_value();
  }
  INFO("named under the null: " << named << " of 300");
  CHECK(named < 27);  // beyond 9% would be beyond chance (binomial sd 1.3% at 5%)
}

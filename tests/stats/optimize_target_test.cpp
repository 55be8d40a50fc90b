// Optimisation to a target on the seed paper's Eq. (20): the band of 39.78 +- 1.27 deg, the contour of
// solutions, the paper's own optimum, fixed factors and an unreachable target.
#include "stats/optimize_target.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "stats/design.hpp"
#include "stats/distributions.hpp"
#include "stats/errors.hpp"
#include "stats/regression.hpp"

using namespace ballast::stats;

namespace {

/// Eq. (20) of the seed paper (actual units; seed-paper.json eq20_actual_units) as a fitted model on its
/// Table 3 design, with Table 4's residual mean square 0.35 on 5 degrees of freedom for the intervals.
FittedModel eq20_model() {
  FittedModel model;
  model.response = "angle_of_repose_deg";
  model.factors = make_factors({0.5, 0.5, 0.0}, {1.0, 1.0, 0.3});
  model.coding = Coding::Actual;
  model.terms = parse_terms("1,B,C,AB,BC,B2,A2B,AB2,B2C,A2B2");
  model.coefficients.resize(10);
  model.coefficients << 27.73, -25.63, 216.87, 132.29, -566.07, 53.91, -80.03, -196.04, 352.53, 121.58;
  const Design design = box_behnken(model.factors, 3);
  const Eigen::MatrixXd x = model_matrix(model.terms, design.actual());
  model.xtx_inverse = (x.transpose() * x).inverse();
  model.residual_ms = 0.35;
  model.residual_df = 5;
  return model;
}

const TargetGoal kPaperGoal{39.78, 1.27};  // seed paper section 5.2: (39.78 +- 1.27) deg

}  // namespace

TEST_CASE("the paper's optimum (0.72, 0.56, 0.27) predicts 38.71 deg: in the band, 1.07 below the target",
          "[stats][optimize]") {
  const FittedModel model = eq20_model();
  const TargetSetting paper =
      evaluate_setting(model, kPaperGoal, Eigen::Vector3d(0.72, 0.56, 0.27), Eigen::Vector3d::Zero(), 0.95);
  CHECK(paper.prediction.value == Approx(38.71).margin(0.005));  // Eq. (20) at the paper's optimum
  CHECK(paper.miss == Approx(-1.07).margin(0.005));
  CHECK(paper.in_band);
  // Prediction interval, Montgomery Eq. 10.40: y +- t_{0.025, 5} sqrt(MS_E (1 + x0' (X'X)^-1 x0)).
  const double half = t_quantile(0.975, 5) * std::sqrt(0.35 * (1.0 + model.variance_factor(paper.actual)));
  CHECK(paper.prediction.pi_high - paper.prediction.value == Approx(half));
  CHECK(paper.prediction.value - paper.prediction.pi_low == Approx(half));
}

TEST_CASE("optimising Eq. 20 to 39.78 +- 1.27 finds settings on the target and samples the contour",
          "[stats][optimize]") {
  const FittedModel model = eq20_model();
  const TargetResult result = optimise_to_target(model, kPaperGoal, {});
  REQUIRE(result.target_reached);
  CHECK(result.band_reached);
  CHECK(result.best.prediction.value == Approx(39.78).epsilon(1e-9));
  CHECK(result.best.in_band);
  CHECK(result.best.prediction.pi_low < 39.78);
  CHECK(result.best.prediction.pi_high > 39.78);
  REQUIRE(result.contour.size() >= 10);
  for (const TargetSetting& setting : result.contour) {
    CHECK(setting.prediction.value == Approx(39.78).epsilon(1e-9));
    CHECK_NOTHROW(check_within_limits(model.factors, setting.actual, "contour"));
    CHECK(setting.distance_coded >= result.best.distance_coded - 1e-9);
  }
  // Brute force over a fine grid: no grid point within 0.02 deg of the target is much nearer the centre
  // than the reported solution (the grid spacing, 0.025 coded, bounds how much nearer one could look).
  double nearest = 1e9;
  for (int i = 0; i <= 80; ++i) {
    for (int j = 0; j <= 80; ++j) {
      for (int k = 0; k <= 80; ++k) {
        const Eigen::Vector3d coded(-1 + i / 40.0, -1 + j / 40.0, -1 + k / 40.0);
        if (std::fabs(model.predict_coded(coded) - 39.78) < 0.02) nearest = std::min(nearest, coded.norm());
      }
    }
  }
  REQUIRE(nearest < 1e9);
  CHECK(result.best.distance_coded <= nearest + 0.01);
  CHECK(result.best.distance_coded >= nearest - 0.05);
}

TEST_CASE("with A fixed at its middle the solutions keep A = 0.75", "[stats][optimize]") {
  TargetOptions options;
  options.fixed_actual = {0.75, std::nullopt, std::nullopt};
  const TargetResult result = optimise_to_target(eq20_model(), kPaperGoal, options);
  REQUIRE(result.target_reached);
  CHECK(result.best.actual[0] == Approx(0.75));
  CHECK(result.best.prediction.value == Approx(39.78).epsilon(1e-9));
  for (const TargetSetting& setting : result.contour) CHECK(setting.actual[0] == Approx(0.75));
  options.fixed_actual = {1.2, std::nullopt, std::nullopt};
  CHECK_THROWS_WITH(optimise_to_target(eq20_model(), kPaperGoal, options),
                    Catch::Contains("factor A = 1.2 is outside its limits [0.5, 1]"));
}

TEST_CASE("a target no setting reaches gives the closest setting and its miss", "[stats][optimize]") {
  const FittedModel model = eq20_model();
  const TargetResult result = optimise_to_target(model, {60.0, 1.0}, {});
  CHECK_FALSE(result.target_reached);
  CHECK_FALSE(result.band_reached);
  CHECK(result.contour.empty());
  CHECK(result.best.prediction.value == result.highest.prediction.value);
  CHECK(result.best.miss < -1.0);
  // The highest prediction found is the maximum over a fine grid of the box (to the grid's resolution).
  double grid_max = -1e9;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      for (int k = 0; k <= 40; ++k) {
        grid_max = std::max(
            grid_max, model.predict_coded(Eigen::Vector3d(-1 + i / 20.0, -1 + j / 20.0, -1 + k / 20.0)));
      }
    }
  }
  CHECK(result.highest.prediction.value >= grid_max - 1e-9);
  CHECK(result.highest.prediction.value <= grid_max + 0.05);
  CHECK_THROWS_AS(optimise_to_target(model, {39.78, -1.0}, {}), InputError);
}

// Derringer-Suich desirability: the individual functions and maximisation on models with known optima.
#include "stats/desirability.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "stats/errors.hpp"

using namespace ballast::stats;

namespace {

/// y = b0 + bA A + bB B in coded units over A, B in [-1, 1].
FittedModel linear_model(const std::string& name, double b0, double ba, double bb) {
  FittedModel model;
  model.response = name;
  model.factors = make_factors({-1.0, -1.0}, {1.0, 1.0});
  model.terms = parse_terms("1,A,B");
  model.coefficients = Eigen::Vector3d(b0, ba, bb);
  model.xtx_inverse = Eigen::Matrix3d::Identity();
  model.residual_ms = 1.0;
  model.residual_df = 5;
  return model;
}

}  // namespace

TEST_CASE("individual desirabilities follow Derringer and Suich (1980)", "[stats][desirability]") {
  ResponseGoal target{GoalKind::Target, 38.51, 41.05, 39.78, 1.0, 2.0, 1.0};
  CHECK(individual_desirability(target, 39.78) == 1.0);
  CHECK(individual_desirability(target, 38.51) == 0.0);
  CHECK(individual_desirability(target, 37.0) == 0.0);
  CHECK(individual_desirability(target, (38.51 + 39.78) / 2) == Approx(0.5));
  CHECK(individual_desirability(target, (39.78 + 41.05) / 2) == Approx(0.25));  // exponent t = 2 above target
  const ResponseGoal maximise{GoalKind::Maximize, 0.0, 10.0, 0.0, 2.0, 1.0, 1.0};
  CHECK(individual_desirability(maximise, 5.0) == Approx(0.25));
  CHECK(individual_desirability(maximise, 12.0) == 1.0);
  const ResponseGoal minimise{GoalKind::Minimize, 0.0, 10.0, 0.0, 1.0, 1.0, 1.0};
  CHECK(individual_desirability(minimise, 2.5) == Approx(0.75));
  const ResponseGoal range{GoalKind::InRange, 1.0, 2.0, 0.0, 1.0, 1.0, 1.0};
  CHECK(individual_desirability(range, 1.5) == 1.0);
  CHECK(individual_desirability(range, 2.5) == 0.0);
  CHECK_THROWS_AS(validate_goal({GoalKind::Target, 1.0, 2.0, 3.0, 1.0, 1.0, 1.0}, "goal"), InputError);
}

TEST_CASE("maximising D: separate optima, a compromise, and importance weights", "[stats][desirability]") {
  // y1 = A maximised on [-1, 1] and y2 = B on target 0: both desirabilities reach 1 at A = 1, B = 0.
  const ResponseGoal up{GoalKind::Maximize, -1.0, 1.0, 0.0, 1.0, 1.0, 1.0};
  const ResponseGoal on_zero{GoalKind::Target, -1.0, 1.0, 0.0, 1.0, 1.0, 1.0};
  const auto both =
      maximise_desirability({linear_model("y1", 0, 1, 0), linear_model("y2", 0, 0, 1)}, {up, on_zero}, {});
  CHECK(both.overall == Approx(1.0).margin(1e-6));
  CHECK(both.actual[0] == Approx(1.0).margin(1e-6));
  CHECK(both.actual[1] == Approx(0.0).margin(1e-6));
  // y1 = A and y2 = -A both maximised: d1 d2 = (1 + A)(1 - A) / 4 peaks at A = 0, D = 0.5.
  const std::vector<FittedModel> opposed{linear_model("y1", 0, 1, 0), linear_model("y2", 0, -1, 0)};
  const auto compromise = maximise_desirability(opposed, {up, up}, {});
  CHECK(compromise.actual[0] == Approx(0.0).margin(1e-5));
  CHECK(compromise.overall == Approx(0.5).margin(1e-8));
  // Importance 2 on y1: maximise 2 ln(1 + A) + ln(1 - A), so A = 1/3.
  ResponseGoal important = up;
  important.importance = 2.0;
  const auto weighted = maximise_desirability(opposed, {important, up}, {});
  CHECK(weighted.actual[0] == Approx(1.0 / 3.0).margin(1e-5));
  // A fixed factor stays put.
  const auto fixed = maximise_desirability(opposed, {up, up}, {0.5, std::nullopt});
  CHECK(fixed.actual[0] == 0.5);
  CHECK(fixed.overall == Approx(std::sqrt(0.75 * 0.25)));
}

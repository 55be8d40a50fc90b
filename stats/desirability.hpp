#pragma once
/// Several responses at once: Derringer & Suich (1980) desirability functions, one per response, combined
/// into a weighted geometric mean that is maximised over the factor box (Montgomery, Design and Analysis of
/// Experiments, 8th ed., section 11.3.4; Design-Expert's numerical optimisation with importance weights).
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "stats/fitted_model.hpp"

namespace ballast::stats {

/// What a response should do.
enum class GoalKind {
  Maximize,  ///< d = 0 below low, ((y - low) / (high - low))^weight up to high, 1 above
  Minimize,  ///< d = 1 below low, ((high - y) / (high - low))^weight down to high, 0 above
  Target,    ///< d = 1 at target, falling to 0 at low and at high with weights weight and weight_high
  InRange,   ///< d = 1 within [low, high], 0 outside
};

/// One response's goal.
struct ResponseGoal {
  GoalKind kind = GoalKind::Target;  ///< what the response should do
  double low = 0.0;                  ///< lower limit L
  double high = 1.0;                 ///< upper limit U
  double target = 0.5;               ///< for Target, with low < target < high
  double weight = 1.0;               ///< exponent s (below the target for Target)
  double weight_high = 1.0;          ///< exponent t above the target (Target only)
  double importance = 1.0;  ///< r_i in D = (prod d_i^r_i)^(1 / sum r_i), from 1 to 5 in Design-Expert
};

/// Checks a goal's limits and weights; throws InputError naming `what` and the reason.
void validate_goal(const ResponseGoal& goal, const std::string& what);

/// The desirability of one predicted value (Derringer & Suich 1980, Eqs. 2-4).
double individual_desirability(const ResponseGoal& goal, double y);

/// The overall desirability: the importance-weighted geometric mean of the individual ones.
double overall_desirability(const std::vector<ResponseGoal>& goals, const std::vector<double>& predictions);

/// The best setting found.
struct DesirabilityResult {
  Eigen::VectorXd actual;              ///< factor settings
  std::vector<double> predictions;     ///< per response
  std::vector<double> desirabilities;  ///< per response
  double overall = 0.0;                ///< D
};

/// Maximises D over the factor limits (all models must share factors), fixed factors held (per factor,
/// actual units; empty: none). Multi-start compass search from a grid. Throws InputError for mismatched
/// models, bad goals, or a fixed value outside its limits.
DesirabilityResult maximise_desirability(const std::vector<FittedModel>& models,
                                         const std::vector<ResponseGoal>& goals,
                                         const std::vector<std::optional<double>>& fixed_actual);

}  // namespace ballast::stats

#include "stats/desirability.hpp"

#include <algorithm>
#include <cmath>

#include "stats/box_search.hpp"
#include "stats/errors.hpp"

namespace ballast::stats {

void validate_goal(const ResponseGoal& goal, const std::string& what) {
  if (!std::isfinite(goal.low) || !std::isfinite(goal.high) || !(goal.low < goal.high)) {
    throw InputError(what + ": low must be below high");
  }
  if (goal.kind == GoalKind::Target && !(goal.target > goal.low && goal.target < goal.high)) {
    throw InputError(what + ": the target must lie between low and high");
  }
  if (!(goal.weight > 0.0) || !(goal.weight_high > 0.0) || !std::isfinite(goal.weight) ||
      !std::isfinite(goal.weight_high)) {
    throw InputError(what + ": weights must be > 0");
  }
  if (!(goal.importance > 0.0) || !std::isfinite(goal.importance))
    throw InputError(what + ": importance must be > 0");
}

double individual_desirability(const ResponseGoal& goal, double y) {
  switch (goal.kind) {
    case GoalKind::Maximize:
      if (y <= goal.low) return 0.0;
      if (y >= goal.high) return 1.0;
      return std::pow((y - goal.low) / (goal.high - goal.low), goal.weight);
    case GoalKind::Minimize:
      if (y <= goal.low) return 1.0;
      if (y >= goal.high) return 0.0;
      return std::pow((goal.high - y) / (goal.high - goal.low), goal.weight);
    case GoalKind::Target:
      if (y < goal.low || y > goal.high) return 0.0;
      if (y <= goal.target) return std::pow((y - goal.low) / (goal.target - goal.low), goal.weight);
      return std::pow((goal.high - y) / (goal.high - goal.target), goal.weight_high);
    case GoalKind::InRange:
      return y >= goal.low && y <= goal.high ? 1.0 : 0.0;
  }
  return 0.0;
}

double overall_desirability(const std::vector<ResponseGoal>& goals, const std::vector<double>& predictions) {
  double log_sum = 0.0, importance = 0.0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const double d = individual_desirability(goals[i], predictions[i]);
    if (d <= 0.0) return 0.0;
    log_sum += goals[i].importance * std::log(d);
    importance += goals[i].importance;
  }
  return std::exp(log_sum / importance);
}

DesirabilityResult maximise_desirability(const std::vector<FittedModel>& models,
                                         const std::vector<ResponseGoal>& goals,
                                         const std::vector<std::optional<double>>& fixed_actual) {
  if (models.empty() || models.size() != goals.size())
    throw InputError("desirability: one goal per model is needed");
  for (std::size_t m = 0; m < models.size(); ++m) {
    validate_model(models[m]);
    validate_goal(goals[m], "goal of " + models[m].response);
    if (models[m].factors.size() != models[0].factors.size()) {
      throw InputError("desirability: the models must have the same factors");
    }
    for (std::size_t i = 0; i < models[0].factors.size(); ++i) {
      const Factor &a = models[0].factors[i], &b = models[m].factors[i];
      if (a.low != b.low || a.high != b.high) {
        throw InputError("desirability: factor " + a.letter + " has different limits in " +
                         models[0].response + " and " + models[m].response);
      }
    }
  }
  const std::vector<Factor>& factors = models[0].factors;
  const std::size_t k = factors.size();
  BoxFreedom freedom{std::vector<bool>(k, true), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k))};
  if (!fixed_actual.empty()) {
    if (fixed_actual.size() != k) throw InputError("fix: one entry per factor is needed");
    Eigen::VectorXd values = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k));
    for (std::size_t i = 0; i < k; ++i)
      values[static_cast<Eigen::Index>(i)] = fixed_actual[i].value_or(factors[i].centre());
    check_within_limits(factors, values, "fix");
    for (std::size_t i = 0; i < k; ++i) {
      if (!fixed_actual[i]) continue;
      freedom.free[i] = false;
      freedom.fixed[static_cast<Eigen::Index>(i)] =
          std::clamp(factors[i].to_coded(*fixed_actual[i]), -1.0, 1.0);
    }
  }
  const auto predictions_at = [&](const Eigen::VectorXd& coded) {
    std::vector<double> values;
    for (const FittedModel& model : models) values.push_back(model.predict_coded(coded));
    return values;
  };
  // D is flat (zero) wherever some response is outside its limits; the sum of the individual desirabilities
  // breaks the tie, so a search that starts there still climbs towards the acceptable region.
  const auto score = [&](const Eigen::VectorXd& coded) {
    const std::vector<double> y = predictions_at(coded);
    double partial = 0.0;
    for (std::size_t i = 0; i < goals.size(); ++i) partial += individual_desirability(goals[i], y[i]);
    return overall_desirability(goals, y) + 1e-6 * partial / static_cast<double>(goals.size());
  };
  std::vector<Eigen::VectorXd> starts = start_points(freedom, 5, 3125, 1);
  std::sort(starts.begin(), starts.end(),
            [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return score(a) > score(b); });
  Eigen::VectorXd best = starts.front();
  for (std::size_t s = 0; s < std::min<std::size_t>(10, starts.size()); ++s) {
    const Eigen::VectorXd end = compass_ascent(score, starts[s], freedom);
    if (score(end) > score(best)) best = end;
  }
  DesirabilityResult result;
  result.actual.resize(static_cast<Eigen::Index>(k));
  for (std::size_t i = 0; i < k; ++i)
    result.actual[static_cast<Eigen::Index>(i)] = factors[i].to_actual(best[static_cast<Eigen::Index>(i)]);
  result.predictions = predictions_at(best);
  for (std::size_t i = 0; i < goals.size(); ++i) {
    result.desirabilities.push_back(individual_desirability(goals[i], result.predictions[i]));
  }
  result.overall = overall_desirability(goals, result.predictions);
  return result;
}

}  // namespace ballast::stats

#include "stats/optimize_target.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "stats/box_search.hpp"
#include "stats/errors.hpp"

namespace ballast::stats {

namespace {

Eigen::VectorXd coded_of(const std::vector<Factor>& factors, const Eigen::VectorXd& actual) {
  Eigen::VectorXd coded(actual.size());
  for (Eigen::Index i = 0; i < actual.size(); ++i)
    coded[i] = factors[static_cast<std::size_t>(i)].to_coded(actual[i]);
  return coded;
}

Eigen::VectorXd actual_of(const std::vector<Factor>& factors, const Eigen::VectorXd& coded) {
  Eigen::VectorXd actual(coded.size());
  for (Eigen::Index i = 0; i < coded.size(); ++i)
    actual[i] = factors[static_cast<std::size_t>(i)].to_actual(coded[i]);
  return actual;
}

/// The gradient with the fixed coordinates zeroed.
Eigen::VectorXd free_gradient(const FittedModel& model, const Eigen::VectorXd& x, const BoxFreedom& freedom) {
  Eigen::VectorXd g = model.gradient_coded(x);
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    if (!freedom.free[static_cast<std::size_t>(i)]) g[i] = 0.0;
  }
  return g;
}

/// Newton steps along the gradient onto the contour prediction = target, kept in the box. Returns the
/// point if it converged.
std::optional<Eigen::VectorXd> project_to_contour(const FittedModel& model, double target, Eigen::VectorXd x,
                                                  const BoxFreedom& freedom, double tolerance) {
  double r = model.predict_coded(x) - target;
  for (int iteration = 0; iteration < 100; ++iteration) {
    if (std::fabs(r) <= tolerance) return x;
    const Eigen::VectorXd g = free_gradient(model, x, freedom);
    const double g2 = g.squaredNorm();
    if (g2 == 0.0) return std::nullopt;
    double step = 1.0;
    bool moved = false;
    while (step > 1e-6) {
      const Eigen::VectorXd next = clamp_to_box(x - step * r * g / g2, freedom);
      const double r_next = model.predict_coded(next) - target;
      if (std::fabs(r_next) < std::fabs(r)) {
        x = next;
        r = r_next;
        moved = true;
        break;
      }
      step *= 0.5;
    }
    if (!moved) return std::nullopt;
  }
  return std::fabs(r) <= tolerance ? std::optional<Eigen::VectorXd>(x) : std::nullopt;
}

double free_distance(const Eigen::VectorXd& x, const Eigen::VectorXd& reference, const BoxFreedom& freedom) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (freedom.free[static_cast<std::size_t>(i)]) sum += std::pow(x[i] - reference[i], 2);
  }
  return std::sqrt(sum);
}

/// Slides along the contour towards the reference: a step against the tangential part of (x - reference),
/// then back onto the contour; the step halves when the distance does not shrink.
Eigen::VectorXd slide_towards(const FittedModel& model, double target, Eigen::VectorXd x,
                              const Eigen::VectorXd& reference, const BoxFreedom& freedom, double tolerance) {
  double distance = free_distance(x, reference, freedom);
  double step = 0.5;
  for (int iteration = 0; iteration < 400 && step > 1e-9; ++iteration) {
    const Eigen::VectorXd g = free_gradient(model, x, freedom);
    Eigen::VectorXd d = x - reference;
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      if (!freedom.free[static_cast<std::size_t>(i)]) d[i] = 0.0;
    }
    const double g2 = g.squaredNorm();
    if (g2 > 0.0) d -= (d.dot(g) / g2) * g;
    if (d.norm() < 1e-14) break;
    const auto next =
        project_to_contour(model, target, clamp_to_box(x - step * d, freedom), freedom, tolerance);
    if (next && free_distance(*next, reference, freedom) < distance - 1e-15) {
      x = *next;
      distance = free_distance(x, reference, freedom);
      step = std::min(0.5, 1.5 * step);
    } else {
      step *= 0.5;
    }
  }
  return x;
}

/// Picks up to `count` points spread over `points`, starting with points[0] and then each time the one
/// farthest from those already picked (Gonzalez 1985).
std::vector<Eigen::VectorXd> spread_out(const std::vector<Eigen::VectorXd>& points, std::size_t count) {
  std::vector<Eigen::VectorXd> picked;
  if (points.empty() || count == 0) return picked;
  std::vector<double> nearest(points.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  while (picked.size() < count) {
    picked.push_back(points[next]);
    double farthest = -1.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      nearest[i] = std::min(nearest[i], (points[i] - picked.back()).norm());
      if (nearest[i] > farthest) {
        farthest = nearest[i];
        next = i;
      }
    }
    if (farthest < 1e-6) break;
  }
  return picked;
}

}  // namespace

TargetSetting evaluate_setting(const FittedModel& model, const TargetGoal& goal,
                               const Eigen::VectorXd& actual, const Eigen::VectorXd& reference_coded,
                               double confidence) {
  if (actual.size() != static_cast<Eigen::Index>(model.factors.size())) {
    throw InputError("setting: one value per factor is needed");
  }
  check_within_limits(model.factors, actual, "setting");
  TargetSetting setting;
  setting.actual = actual;
  setting.coded = coded_of(model.factors, actual);
  setting.prediction = predict_with_intervals(model, actual, confidence);
  setting.miss = setting.prediction.value - goal.target;
  setting.in_band = std::fabs(setting.miss) <= goal.tolerance * (1.0 + 1e-12);
  setting.distance_coded = (setting.coded - reference_coded).norm();
  return setting;
}

TargetResult optimise_to_target(const FittedModel& model, const TargetGoal& goal,
                                const TargetOptions& options) {
  validate_model(model);
  const std::size_t k = model.factors.size();
  if (!std::isfinite(goal.target)) throw InputError("target: must be a finite number");
  if (!(goal.tolerance >= 0.0) || !std::isfinite(goal.tolerance)) throw InputError("tolerance: must be >= 0");
  if (!options.fixed_actual.empty() && options.fixed_actual.size() != k) {
    throw InputError("fix: one entry per factor is needed");
  }
  BoxFreedom freedom{std::vector<bool>(k, true), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k))};
  for (std::size_t i = 0; i < options.fixed_actual.size(); ++i) {
    if (!options.fixed_actual[i]) continue;
    const Factor& factor = model.factors[i];
    const double value = *options.fixed_actual[i];
    if (!(value >= factor.low - 1e-9 * (factor.high - factor.low) &&
          value <= factor.high + 1e-9 * (factor.high - factor.low))) {
      char text[200];
      std::snprintf(text, sizeof text, "fix: factor %s = %g is outside its limits [%g, %g]",
                    factor.letter.c_str(), value, factor.low, factor.high);
      throw InputError(text);
    }
    freedom.free[i] = false;
    freedom.fixed[static_cast<Eigen::Index>(i)] = std::clamp(factor.to_coded(value), -1.0, 1.0);
  }
  Eigen::VectorXd reference = clamp_to_box(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k)), freedom);
  std::string reference_name = "the design centre";
  if (options.reference_actual) {
    if (options.reference_actual->size() != static_cast<Eigen::Index>(k)) {
      throw InputError("from: one value per factor is needed");
    }
    check_within_limits(model.factors, *options.reference_actual, "from");
    reference = clamp_to_box(coded_of(model.factors, *options.reference_actual), freedom);
    reference_name = "the given start point";
  }

  TargetResult result;
  result.goal = goal;
  result.reference_coded = reference;
  const auto setting_at = [&](const Eigen::VectorXd& coded) {
    return evaluate_setting(model, goal, actual_of(model.factors, clamp_to_box(coded, freedom)), reference,
                            options.confidence);
  };

  // The range of predictions in the box, from the best grid points by projected descent.
  const std::vector<Eigen::VectorXd> starts = start_points(freedom, 9, 4096, options.seed);
  const auto extreme = [&](double sign) {
    std::vector<std::pair<double, std::size_t>> ranked;
    for (std::size_t i = 0; i < starts.size(); ++i)
      ranked.emplace_back(sign * model.predict_coded(starts[i]), i);
    std::sort(ranked.begin(), ranked.end());
    Eigen::VectorXd best = starts[ranked.front().second];
    double best_value = sign * model.predict_coded(best);
    for (std::size_t r = 0; r < std::min<std::size_t>(8, ranked.size()); ++r) {
      const Eigen::VectorXd end = projected_descent(
          [&](const Eigen::VectorXd& x) { return sign * model.predict_coded(x); },
          [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(sign * free_gradient(model, x, freedom)); },
          starts[ranked[r].second], freedom);
      if (sign * model.predict_coded(end) < best_value) {
        best = end;
        best_value = sign * model.predict_coded(end);
      }
    }
    return best;
  };
  result.lowest = setting_at(extreme(1.0));
  result.highest = setting_at(extreme(-1.0));

  const double scale = std::max({1.0, std::fabs(goal.target), std::fabs(result.highest.prediction.value),
                                 std::fabs(result.lowest.prediction.value)});
  const double tolerance = 1e-12 * scale;
  result.target_reached = result.lowest.prediction.value <= goal.target + tolerance &&
                          result.highest.prediction.value >= goal.target - tolerance;
  if (!result.target_reached) {
    result.best = goal.target < result.lowest.prediction.value ? result.lowest : result.highest;
    result.band_reached = result.best.in_band;
    result.rule =
        "no setting within the limits reaches the target: the setting whose prediction comes closest";
    return result;
  }
  result.band_reached = true;

  // Points on the contour, from every start point.
  std::vector<Eigen::VectorXd> on_contour;
  for (const Eigen::VectorXd& start : starts) {
    if (auto point = project_to_contour(model, goal.target, start, freedom, tolerance))
      on_contour.push_back(*point);
  }
  if (on_contour.empty()) {
    // The extremes bracket the target, so the segment between them crosses it.
    if (auto point = project_to_contour(
            model, goal.target, 0.5 * (result.lowest.coded + result.highest.coded), freedom, tolerance)) {
      on_contour.push_back(*point);
    } else {
      result.best =
          std::fabs(result.lowest.miss) < std::fabs(result.highest.miss) ? result.lowest : result.highest;
      result.rule = "the contour search did not converge: the extreme setting closest to the target";
      return result;
    }
  }
  std::sort(on_contour.begin(), on_contour.end(), [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return free_distance(a, reference, freedom) < free_distance(b, reference, freedom);
  });

  // Nearest the reference: slide the nearest few contour points towards it and keep the best.
  Eigen::VectorXd nearest = on_contour.front();
  for (std::size_t i = 0; i < std::min<std::size_t>(12, on_contour.size()); ++i) {
    const Eigen::VectorXd slid =
        slide_towards(model, goal.target, on_contour[i], reference, freedom, tolerance);
    if (free_distance(slid, reference, freedom) < free_distance(nearest, reference, freedom)) nearest = slid;
  }
  result.best = setting_at(nearest);
  result.rule = "on the target contour, the setting nearest " + reference_name + " in coded units";

  std::vector<Eigen::VectorXd> pool{nearest};
  pool.insert(pool.end(), on_contour.begin(), on_contour.end());
  for (const Eigen::VectorXd& point : spread_out(pool, options.contour_samples)) {
    result.contour.push_back(setting_at(point));
  }
  std::sort(result.contour.begin(), result.contour.end(), [](const TargetSetting& a, const TargetSetting& b) {
    return a.distance_coded < b.distance_coded;
  });
  return result;
}

}  // namespace ballast::stats

#include "stats/box_search.hpp"

#include <algorithm>
#include <cmath>

#include "stats/random.hpp"

namespace ballast::stats {

Eigen::VectorXd clamp_to_box(const Eigen::VectorXd& x, const BoxFreedom& freedom) {
  Eigen::VectorXd out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    out[i] = freedom.free[static_cast<std::size_t>(i)] ? std::clamp(x[i], -1.0, 1.0) : freedom.fixed[i];
  }
  return out;
}

std::vector<Eigen::VectorXd> start_points(const BoxFreedom& freedom, int per_axis, std::size_t max_points,
                                          std::uint64_t seed) {
  std::vector<std::size_t> axes;
  for (std::size_t i = 0; i < freedom.free.size(); ++i) {
    if (freedom.free[i]) axes.push_back(i);
  }
  const Eigen::VectorXd centre = clamp_to_box(Eigen::VectorXd::Zero(freedom.fixed.size()), freedom);
  std::vector<Eigen::VectorXd> points;
  const double grid_size = std::pow(static_cast<double>(per_axis), static_cast<double>(axes.size()));
  if (grid_size <= static_cast<double>(max_points)) {
    const auto count = static_cast<std::size_t>(grid_size);
    for (std::size_t index = 0; index < count; ++index) {
      Eigen::VectorXd point = centre;
      std::size_t rest = index;
      for (std::size_t axis : axes) {
        const auto level = static_cast<double>(rest % static_cast<std::size_t>(per_axis));
        rest /= static_cast<std::size_t>(per_axis);
        point[static_cast<Eigen::Index>(axis)] = per_axis == 1 ? 0.0 : -1.0 + 2.0 * level / (per_axis - 1);
      }
      points.push_back(point);
    }
    return points;
  }
  RandomStream random(seed);
  points.push_back(centre);
  while (points.size() < max_points) {
    Eigen::VectorXd point = centre;
    for (std::size_t axis : axes) point[static_cast<Eigen::Index>(axis)] = 2.0 * random.uniform() - 1.0;
    points.push_back(point);
  }
  return points;
}

Eigen::VectorXd projected_descent(const std::function<double(const Eigen::VectorXd&)>& value,
                                  const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& gradient,
                                  Eigen::VectorXd x, const BoxFreedom& freedom) {
  x = clamp_to_box(x, freedom);
  double fx = value(x);
  double step = 1.0;
  for (int iteration = 0; iteration < 500 && step > 1e-12; ++iteration) {
    const Eigen::VectorXd g = gradient(x);
    const double g_norm = g.norm();
    if (g_norm == 0.0) break;
    const Eigen::VectorXd next = clamp_to_box(x - step * g / g_norm, freedom);
    const double f_next = value(next);
    if (f_next < fx) {
      if ((next - x).norm() < 1e-13) break;
      x = next;
      fx = f_next;
      step = std::min(1.0, 2.0 * step);
    } else {
      step *= 0.5;
    }
  }
  return x;
}

Eigen::VectorXd compass_ascent(const std::function<double(const Eigen::VectorXd&)>& value, Eigen::VectorXd x,
                               const BoxFreedom& freedom) {
  x = clamp_to_box(x, freedom);
  double fx = value(x);
  for (double step = 0.25; step > 1e-7;) {
    bool improved = false;
    for (std::size_t axis = 0; axis < freedom.free.size(); ++axis) {
      if (!freedom.free[axis]) continue;
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd trial = x;
        trial[static_cast<Eigen::Index>(axis)] += sign * step;
        trial = clamp_to_box(trial, freedom);
        const double f_trial = value(trial);
        if (f_trial > fx) {
          x = trial;
          fx = f_trial;
          improved = true;
        }
      }
    }
    if (!improved) step *= 0.5;
  }
  return x;
}

}  // namespace ballast::stats

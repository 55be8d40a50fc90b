#pragma once
/// The predicted response on a grid over two factors with the others held (the seed paper's Fig. 8).
#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "stats/fitted_model.hpp"

namespace ballast::stats {

/// A grid of predictions.
struct SurfaceGrid {
  std::size_t x_factor = 0, y_factor = 1;  ///< factor indices of the axes
  Eigen::VectorXd x, y;                    ///< axis values, actual units, from low to high limit
  Eigen::MatrixXd z;                       ///< z(i, j) = prediction at y[i], x[j]
  Eigen::VectorXd held_actual;             ///< the setting of every factor (axes' entries unused)
};

/// Predictions over `x_points` x `y_points` evenly spaced values of two different factors between their
/// limits, the others at `held_actual` entries (per factor; empty: the centre). Throws InputError for equal
/// or unknown axes, fewer than 2 or more than 1001 points per axis, or a held value outside its limits.
SurfaceGrid predicted_surface(const FittedModel& model, std::size_t x_factor, std::size_t y_factor,
                              std::size_t x_points, std::size_t y_points,
                              const std::vector<std::optional<double>>& held_actual);

}  // namespace ballast::stats

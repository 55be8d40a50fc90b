#include "stats/surface_grid.hpp"

#include "stats/errors.hpp"

namespace ballast::stats {

SurfaceGrid predicted_surface(const FittedModel& model, std::size_t x_factor, std::size_t y_factor,
                              std::size_t x_points, std::size_t y_points,
                              const std::vector<std::optional<double>>& held_actual) {
  validate_model(model);
  const std::size_t k = model.factors.size();
  if (x_factor >= k || y_factor >= k) throw InputError("surface: the axes must be factors of the model");
  if (x_factor == y_factor) throw InputError("surface: the two axes must be different factors");
  if (x_points < 2 || y_points < 2 || x_points > 1001 || y_points > 1001) {
    throw InputError("surface: 2 to 1001 points per axis");
  }
  if (!held_actual.empty() && held_actual.size() != k) throw InputError("surface: one held value per factor");
  SurfaceGrid grid;
  grid.x_factor = x_factor;
  grid.y_factor = y_factor;
  grid.held_actual.resize(static_cast<Eigen::Index>(k));
  for (std::size_t i = 0; i < k; ++i) {
    const bool given = !held_actual.empty() && held_actual[i];
    grid.held_actual[static_cast<Eigen::Index>(i)] = given ? *held_actual[i] : model.factors[i].centre();
  }
  check_within_limits(model.factors, grid.held_actual, "at");
  const Factor &fx = model.factors[x_factor], &fy = model.factors[y_factor];
  grid.x = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(x_points), fx.low, fx.high);
  grid.y = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(y_points), fy.low, fy.high);
  grid.z.resize(grid.y.size(), grid.x.size());
  Eigen::VectorXd point = grid.held_actual;
  for (Eigen::Index i = 0; i < grid.y.size(); ++i) {
    for (Eigen::Index j = 0; j < grid.x.size(); ++j) {
      point[static_cast<Eigen::Index>(x_factor)] = grid.x[j];
      point[static_cast<Eigen::Index>(y_factor)] = grid.y[i];
      grid.z(i, j) = model.predict(point);
    }
  }
  return grid;
}

}  // namespace ballast::stats

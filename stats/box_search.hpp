#pragma once
/// Local searches inside the coded box [-1, 1]^k with some coordinates held fixed, shared by the target and
/// desirability optimisers: start points, projected gradient descent and compass search.
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <vector>

namespace ballast::stats {

/// Which coordinates may move (true) and the values of those that may not.
struct BoxFreedom {
  std::vector<bool> free;  ///< per factor
  Eigen::VectorXd fixed;   ///< coded values; used where free is false
};

/// The point clamped into [-1, 1] with fixed coordinates reset.
Eigen::VectorXd clamp_to_box(const Eigen::VectorXd& x, const BoxFreedom& freedom);

/// Start points in the box: a regular grid of `per_axis` levels on each free axis when that makes at most
/// `max_points` points, otherwise `max_points` points drawn from `seed` (plus the centre).
std::vector<Eigen::VectorXd> start_points(const BoxFreedom& freedom, int per_axis, std::size_t max_points,
                                          std::uint64_t seed);

/// Minimises a smooth function from `start` by gradient steps projected on the box, halving the step when a
/// step does not lower it (Bertsekas, Nonlinear Programming, section 2.3). Returns the end point.
Eigen::VectorXd projected_descent(const std::function<double(const Eigen::VectorXd&)>& value,
                                  const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& gradient,
                                  Eigen::VectorXd start, const BoxFreedom& freedom);

/// Maximises a function (not necessarily smooth) from `start` by compass search on the free axes (Kolda,
/// Lewis & Torczon 2003), from step 0.25 down to 1e-7.
Eigen::VectorXd compass_ascent(const std::function<double(const Eigen::VectorXd&)>& value,
                               Eigen::VectorXd start, const BoxFreedom& freedom);

}  // namespace ballast::stats

#pragma once
/// Vector types shared by the engine. SI units everywhere.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ballast::engine {
/// A 3-vector in metres, m/s, N, ... as the name of the variable says.
using Vec3 = Eigen::Vector3d;
}  // namespace ballast::engine

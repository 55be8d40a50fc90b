#include "engine/time_step.hpp"

#include <cmath>
#include <numbers>

namespace ballast::engine {

double rayleigh_time(double radius, const Material& material) {
  const double nu = material.poisson_ratio;
  return std::numbers::pi * radius * std::sqrt(material.density / material.shear_modulus()) /
         (0.1631 * nu + 0.8766);
}

}  // namespace ballast::engine

#pragma once
/// Critical time step estimates.
#include "engine/material.hpp"

namespace ballast::engine {

/// Rayleigh time of a sphere: T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766) (Li, Xu & Thornton 2005), s.
/// The time a Rayleigh surface wave takes to cross the sphere; a DEM step is a fraction of it.
double rayleigh_time(double radius, const Material& material);

}  // namespace ballast::engine

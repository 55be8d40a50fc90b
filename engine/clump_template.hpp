#pragma once
/// Clump templates (rigid unions of overlapping spheres): their mass properties at unit density.
#include <Eigen/Core>
#include <vector>

#include "engine/vec.hpp"

namespace ballast::engine {

/// One sphere of a clump template, in the template's own frame (m).
struct TemplateSphere {
  Vec3 centre;
  double radius;
};

/// Mass properties of the union of a template's spheres at unit density (volume counted once where spheres
/// overlap).
struct MassProperties {
  /// m^3 (mass = density * volume).
  double volume = 0.0;
  /// Template frame, m.
  Vec3 centre_of_mass = Vec3::Zero();
  /// About the centre of mass, template axes, m^5 (multiply by density for kg m^2).
  Eigen::Matrix3d inertia_per_density = Eigen::Matrix3d::Zero();
  /// Eigenvalues of inertia_per_density, ascending, m^5 (multiply by density for kg m^2).
  Vec3 principal_moments = Vec3::Zero();
  /// Columns: unit axes of the principal moments, in their order; a right-handed frame (det +1).
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();
  /// Stated relative accuracy of volume and principal moments (an estimate from the resolution; 0 if exact).
  double relative_accuracy = 0.0;
};

/// Mass properties of the union of spheres. A single sphere (and any set of disjoint spheres) is computed
/// exactly (analytic); spheres lying wholly inside another are dropped first, so nested sets are exact too.
/// Overlapping spheres are integrated on a grid with `cells_per_diameter` cells across the smallest sphere's
/// diameter (0: the default, 64, for better than 0.25% on volume and moments, worst case): square columns in
/// the template's x-y plane, each integrated exactly along z (the union of the spheres' chords), summed by
/// the centre-point rule; clump_template.cpp gives the measured accuracy. The grid is capped at 2^21 columns;
/// a template needing more is computed coarser and says so in `relative_accuracy` (10 / n^2 at n cells per
/// smallest diameter, or less when only a few tiny spheres set n). Deterministic (no random numbers). Throws
/// SceneError for an empty list, a radius <= 0, a non-finite centre or `cells_per_diameter` < 0.
MassProperties union_mass_properties(const std::vector<TemplateSphere>& spheres, int cells_per_diameter = 0);

}  // namespace ballast::engine

namespace ballast::engine {

/// Extents of a template's spheres along its principal axes (the columns of `mass.principal_axes`), m.
/// Sorted descending they are the shape's L >= I >= S; the second-largest, I, is the sieve size a grading
/// sorts the shape by (a stone passes a square-hole sieve about as wide as its intermediate dimension).
Vec3 principal_extents(const std::vector<TemplateSphere>& spheres, const MassProperties& mass);

/// The sieve size of a template (its second-largest principal extent), m.
double sieve_size(const std::vector<TemplateSphere>& spheres, const MassProperties& mass);

/// The radius, about the centre of mass, of the smallest sphere that holds every sphere of the template (its
/// farthest surface point), in the template's units.
double bounding_radius(const std::vector<TemplateSphere>& spheres, const MassProperties& mass);

}  // namespace ballast::engine

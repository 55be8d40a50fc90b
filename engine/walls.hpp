#pragma once
/// Sphere contact geometry of the analytic walls (plane, finite cylinder).
#include <algorithm>
#include <cmath>

#include "engine/scene.hpp"
#include "engine/vec.hpp"

namespace ballast::engine {

/// Where a sphere touches a wall: the wall's surface point, the unit normal from it to the sphere's centre,
/// and the distance between them (contact when distance < radius).
struct WallPoint {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  double distance = 0.0;  ///< m
};

/// Closest point of a plane (shifted by `offset`) to `centre`. Only the side the normal points to is solid
/// ground: a centre behind the plane gets a negative distance, i.e. a deep overlap.
inline WallPoint closest_point(const PlaneShape& plane, const Vec3& offset, const Vec3& centre);

/// Closest point of an open tube of zero thickness (shifted by `offset`) to `centre`: on its mantle when the
/// centre lies between the end circles, on a rim circle otherwise; the normal points from the surface to the
/// centre, so the tube holds particles inside and pushes away those outside.
inline WallPoint closest_point(const CylinderShape& cylinder, const Vec3& offset, const Vec3& centre);

// Defined here so the per-particle wall loop can inline them.
inline WallPoint closest_point(const PlaneShape& plane, const Vec3& offset, const Vec3& centre) {
  const double signed_distance = plane.normal.dot(centre - (plane.point + offset));
  return {centre - plane.normal * signed_distance, plane.normal, signed_distance};
}

inline WallPoint closest_point(const CylinderShape& cylinder, const Vec3& offset, const Vec3& centre) {
  const Vec3 base = cylinder.base + offset;
  const Vec3 relative = centre - base;
  const double axial = cylinder.axis.dot(relative);
  Vec3 radial = relative - cylinder.axis * axial;
  const double radial_length = radial.norm();
  // On the axis every mantle point is equally near; any perpendicular direction will do.
  const Vec3 radial_unit = radial_length > 0.0 ? Vec3(radial * (1.0 / radial_length))
                                               : Vec3(cylinder.axis.unitOrthogonal());
  if (axial >= 0.0 && axial <= cylinder.height) {
    // Between the end circles the nearest point is on the mantle, straight out along the radial direction:
    // the general case below gives the same, with a square root and a division more.
    const double gap = radial_length - cylinder.radius;
    const Vec3 point = base + cylinder.axis * axial + radial_unit * cylinder.radius;
    if (gap > 0.0) return {point, radial_unit, gap};
    return {point, -radial_unit, -gap};  // inside, or on the surface: the inward side, where the sample sits
  }
  const double clamped_axial = std::clamp(axial, 0.0, cylinder.height);
  const Vec3 point = base + cylinder.axis * clamped_axial + radial_unit * cylinder.radius;
  Vec3 to_centre = centre - point;
  const double distance = to_centre.norm();
  Vec3 normal;
  if (distance > 0.0) {
    normal = to_centre / distance;
  } else {
    normal = -radial_unit;  // centre on the surface: take the inward side, where the sample sits
  }
  return {point, normal, distance};
}

}  // namespace ballast::engine
